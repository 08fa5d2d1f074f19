"""The 32 bits of textureGrad (a level of detail per pixel from its own gradients), texture() with a bias (the
quad's, then per pixel) and textureProj (coordinates times 1 / q, the level of detail from the projected
ones) on mipmapped 'f1' (8-bit path) and 'f4' (float path) textures, on a floor receding to the horizon, one
channel per pixel. One Python source: OpenGL draws its translation."""
import numpy as np
from pipeline.glsl import *
from pipeline.tools.scene import program_pair
from pipeline.transforms import column_major
from _scene_helpers import framebuffer

SIZE = (64, 48)

def vertex(in_pos: vec3, in_uv: vec2, *, mvp: mat4) -> {"v_uv": vec2, "v_q": vec3}:
    p = mvp * vec4(in_pos, 1.0)
    return p, in_uv, vec3(in_uv * p.w, p.w)

def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255), float(bits & 255)) / 255.0

def fragment(v_uv: vec2, v_q: vec3, gl_FragCoord: vec4, *, tex: sampler2D, which: int) -> vec4:
    if which == 0:
        c = textureGrad(tex, v_uv, dFdx(v_uv) * 1.7, dFdy(v_uv) * vec2(0.3, 2.5))
    elif which == 1:
        c = texture(tex, v_uv, gl_FragCoord.x * 0.05 - 1.0)
    else:
        c = textureProj(tex, v_q)
    return pack(floatBitsToUint(c[int(gl_FragCoord.x) % 4]))

def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(5)
    prog = program_pair(ctx, python=(vertex, fragment))
    proj = np.array([[1.0, 0, 0, 0], [0, 6.0, 0, 0], [0, 0, -1.02, -0.2], [0, 0, -1, 0]])
    prog["mvp"].write(column_major(proj))
    floor = np.array([(-1.5, -0.2, -1, 0, 0), (1.5, -0.2, -1, 3, 0), (1.5, -0.2, -60, 3, 60),
                      (-1.5, -0.2, -1, 0, 0), (1.5, -0.2, -60, 3, 60), (-1.5, -0.2, -60, 0, 60)], "f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(floor.tobytes()), "3f 2f", "in_pos", "in_uv")])
    band = 0
    for dtype in ("f1", "f4"):
        data = rng.integers(0, 256, 32 * 32 * 4).astype("u1") if dtype == "f1" else rng.uniform(-2, 2, 32 * 32 * 4).astype("f4")
        tex = ctx.texture((32, 32), 4, data.tobytes(), dtype=dtype)
        tex.build_mipmaps()
        tex.use(0)
        for which in range(3):
            prog["which"].value = which
            ctx.viewport = (0, band * 8, SIZE[0], 8)
            vao.render()
            band += 1
    return fbo
