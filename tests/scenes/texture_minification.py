"""texture() in a fragment shader, its level of detail from the 2x2 quad's coordinates: planes receding to
the horizon, a floor and a ceiling (perspective-correct coordinates, rising minification), one band per texture and filter, with
mipmaps from build_mipmaps. 'f1' textures take llvmpipe's 8-bit path (each quad chooses between the min
and mag filter itself), 'f4' ones its float path; trilinear, NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST
with a NEAREST magnification, power-of-two and other sizes, REPEAT and CLAMP_TO_EDGE, and a lookup in a
helper. The 32 bits of one channel of each lookup go to each pixel (the channel by x % 4), so every bit
shows. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair
from pipeline.transforms import column_major

from _scene_helpers import framebuffer

SIZE = (64, 96)
BAND = 16
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST, NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2700, 0x2701, 0x2702, 0x2703


def vertex(in_pos: vec3, in_uv: vec2, *, mvp: mat4) -> {"v_uv": vec2}:
    return mvp * vec4(in_pos, 1.0), in_uv


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def looked_up(tex: sampler2D, uv: vec2, through_helper: bool) -> vec4:
    if through_helper:
        return texture(tex, uv.yx * 0.75)
    return texture(tex, uv)


def fragment(v_uv: vec2, gl_FragCoord: vec4, *, tex: sampler2D, through_helper: bool) -> vec4:
    c = looked_up(tex, v_uv, through_helper)
    return pack(floatBitsToUint(c[int(gl_FragCoord.x) % 4]))


# (size, dtype, filter, repeat, through a helper)
CONFIGURATIONS = [
    ((32, 32), "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), True, False),
    ((37, 23), "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), False, False),
    ((16, 64), "f1", (LINEAR_MIPMAP_NEAREST, NEAREST), True, True),
    ((32, 32), "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), True, False),
    ((20, 12), "f4", (NEAREST_MIPMAP_LINEAR, NEAREST), False, True),
    ((64, 8), "f1", (NEAREST_MIPMAP_LINEAR, NEAREST), True, False),
]


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(13)
    prog = program_pair(ctx, python=(vertex, fragment))
    projection = np.array([[1.0, 0, 0, 0], [0, 6.0, 0, 0], [0, 0, -1.02, -0.2], [0, 0, -1, 0]])
    # a floor and a ceiling from z = -1 to z = -60: in each band they meet at the horizon
    floor = np.array([(-1.5, -0.2, -1, 0, 0), (1.5, -0.2, -1, 3, 0), (1.5, -0.2, -60, 3, 60),
                      (-1.5, -0.2, -1, 0, 0), (1.5, -0.2, -60, 3, 60), (-1.5, -0.2, -60, 0, 60)], "f4")
    ceiling = floor * np.array([1, -1, 1, 0.7, 0.9], "f4") + np.array([0, 0, 0, 0.3, 0.1], "f4")
    rows = np.concatenate([floor, ceiling[[0, 2, 1, 3, 5, 4]]])
    vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "3f 2f", "in_pos", "in_uv")])
    prog["mvp"].write(column_major(projection))
    prog["tex"].value = 0
    for band, (size, dtype, filter_, repeat, through_helper) in enumerate(CONFIGURATIONS):
        count = size[0] * size[1] * 4
        data = rng.integers(0, 256, count).astype("u1") if dtype == "f1" else rng.uniform(-2, 2, count).astype("f4")
        texture = ctx.texture(size, 4, data.tobytes(), dtype=dtype)
        texture.build_mipmaps()
        texture.filter = filter_
        texture.repeat_x = texture.repeat_y = repeat
        texture.use(0)
        prog["through_helper"].value = through_helper
        ctx.viewport = (0, band * BAND, SIZE[0], BAND)
        vao.render()
    return fbo
