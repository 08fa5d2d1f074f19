"""The 32 bits of sampler2DArray lookups, one channel per pixel (floatBitsToUint into the four bytes): the
layer, round-half-to-even of r clamped to the layers (NaN and infinities give layer 0), then the 2D lookup on
it, as llvmpipe does it (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 3). Each band of rows is one
texture and sampler state: 'f1' (llvmpipe's 8-bit path with REPEAT and CLAMP_TO_EDGE, its float path with a
border colour) and 'f4', non-power-of-two sizes, every filter with the same min and mag image filter, built
mipmaps. Lookups: textureLod, texture() (its quad's level of detail), textureGrad, texture() with a bias,
texelFetch (layers outside read zeros) and textureSize. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 2                 # lookups per row (4 pixels each), rows per configuration and lookup
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 0x2700, 0x2701
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2702, 0x2703


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, tex: sampler2DArray, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    smooth = where.xyz + vec3(where.w * gl_FragCoord.xy, 0.0)
    if lookup == 0:
        c = textureLod(tex, where.xyz, where.w)
    elif lookup == 1:
        c = texture(tex, smooth)
    elif lookup == 2:
        c = textureGrad(tex, where.xyz, vec2(where.w, 0.5 * where.w), vec2(-0.25, 2.0) * where.w)
    elif lookup == 3:
        c = texture(tex, smooth, where.w * 40.0 - 1.0)
    elif lookup == 4:
        c = texelFetch(tex, ivec3(where.xyz * 8.0), int(where.w))
    else:
        c = vec4(vec3(textureSize(tex, int(where.w))), 0.0)
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (size, dtype, (min, mag) filter, wrap: True REPEAT, False CLAMP_TO_EDGE, a colour: a sampler's border)
CONFIGURATIONS = [
    ((8, 8, 3), "f1", (NEAREST, NEAREST), True), ((8, 8, 3), "f1", (LINEAR, LINEAR), False),
    ((5, 7, 4), "f4", (LINEAR, LINEAR), True), ((5, 7, 4), "f1", (LINEAR, LINEAR), (0.25, 0.5, 0.75, 1.0)),
    ((16, 16, 2), "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), True),
    ((16, 16, 2), "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), False),
    ((12, 20, 3), "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), True),
    ((12, 20, 3), "f4", (NEAREST_MIPMAP_LINEAR, NEAREST), (1.0, 0.0, -2.0, 0.5)),
    ((16, 8, 5), "f1", (LINEAR_MIPMAP_NEAREST, LINEAR), False),
]
LOOKUPS = 6
SIZE = (SAMPLES * 4, BAND * LOOKUPS * len(CONFIGURATIONS))
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.5, 1.5, 2.5, -0.5, -0.0, 1e30, 1e-40], np.float32)


def coordinates(rng, count, layers, lookup):
    st = rng.uniform(-0.5, 1.5, (count, 2))
    r = np.where(rng.random(count) < 0.5, rng.integers(-1, layers + 1, count) + rng.choice([0.0, 0.5, -0.5], count),
                 rng.uniform(-1, layers + 1, count))
    where = np.column_stack([st, r]).astype(np.float32)
    special = rng.random((count, 3)) < 0.06
    where = np.where(special, rng.choice(SPECIAL, (count, 3)), where)
    scale = [rng.uniform(-1.5, 5.0, count), 10.0 ** rng.uniform(-4, -0.5, count), 10.0 ** rng.uniform(-3, 0, count),
             10.0 ** rng.uniform(-4, -1, count), rng.integers(-1, 4, count), rng.integers(-1, 6, count)][lookup]
    if lookup == 4:
        where = np.column_stack([rng.integers(-1, 18, (count, 2)), rng.integers(-1, layers + 1, count)]) / 8.0
    return np.column_stack([where, scale]).astype(np.float32)


def texels(rng, size, dtype):
    count = size[0] * size[1] * size[2] * 4
    if dtype == "f1":
        return rng.integers(0, 256, count, dtype=np.uint8)
    return rng.uniform(-4, 4, count).astype("f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(23)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    where = np.zeros((SIZE[1], SAMPLES, 4), np.float32)
    for band, (size, _, _, _) in enumerate(CONFIGURATIONS):
        for lookup in range(LOOKUPS):
            first = (band * LOOKUPS + lookup) * BAND
            where[first:first + BAND] = coordinates(rng, BAND * SAMPLES, size[2], lookup).reshape(BAND, SAMPLES, 4)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["tex"].value = 1
    for band, (size, dtype, filter_, wrap) in enumerate(CONFIGURATIONS):
        array = ctx.texture_array(size, 4, texels(rng, size, dtype).tobytes(), dtype=dtype)
        if filter_[0] not in (NEAREST, LINEAR):
            array.build_mipmaps()
        array.filter = filter_
        sampler = None
        if isinstance(wrap, bool):
            array.repeat_x = array.repeat_y = wrap
        else:
            sampler = ctx.sampler(filter=filter_, border_color=wrap)
            sampler.use(1)
        array.use(1)
        for lookup in range(LOOKUPS):
            prog["lookup"].value = lookup
            ctx.viewport = (0, (band * LOOKUPS + lookup) * BAND, SIZE[0], BAND)
            quad.render()
        if sampler is not None:
            sampler.clear(1)
    return fbo
