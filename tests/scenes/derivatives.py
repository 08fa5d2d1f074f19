"""dFdx, dFdy and fwidth, their 32 bits one per pixel (floatBitsToInt into the four bytes), on 40 small
random triangles: quads at even window coordinates, helper pixels outside a triangle shaded from their
extrapolated varyings (dFdx(v * v) at an edge uses them), derivatives of varyings, of products, of
gl_FragCoord and of vectors, inside branches the quad's pixels take differently (k differs within a quad),
in a loop whose trip count differs per pixel, after a discard in a neighbour, and in helpers (one calling
another, with an early return and a loop). The fragment shader then runs over 2x2 quads in lockstep
(compiler/quads.py), as llvmpipe's SIMD lanes do. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (48, 40)


def vertex(in_pos: vec2, in_a: vec3) -> {"v_a": vec3, "v_b": noperspective(float)}:
    return vec4(in_pos, 0.0, 1.0), in_a, in_a.x * in_a.y


def pack(x: float) -> vec4:
    bits = floatBitsToInt(x)
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def slope(p: vec3, k: int) -> float:
    if k == 1:
        return dFdy(p.y)
    s = 0.0
    for i in range(k):
        s += dFdx(p.x * float(i))
    return s + edge(p)


def edge(p: vec3) -> float:
    return fwidth(p.z * p.x)


def fragment(v_a: vec3, v_b: float, gl_FragCoord: vec4) -> vec4:
    x, y = int(gl_FragCoord.x), int(gl_FragCoord.y)
    k = (x + 3 * y) % 7
    q = v_a * v_a.yzx
    if x % 7 == 3 and y % 5 == 1:
        discard()
    total = 0.0
    for i in range(x % 3 + 1):
        total += dFdy(q.z * float(i + 1))
    if k == 0:
        return pack(dFdx(q.x))
    elif k == 1:
        return pack(dFdy(q.y * v_a.z))
    elif k == 2:
        return pack(fwidth(v_a).z)
    elif k == 3:
        return pack(dFdx(gl_FragCoord.y * v_a.x) + dFdy(gl_FragCoord.x * v_b))
    elif k == 4:
        s = sin(v_a.x * 3.0)
        return pack(dFdx(s) * 100.0 + fwidth(v_b))
    elif k == 5:
        return pack(slope(q, x % 3))
    return pack(total)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(21)
    prog = program_pair(ctx, python=(vertex, fragment))
    corners = rng.uniform(-1.1, 1.1, (40, 1, 2)) + rng.uniform(-0.35, 0.35, (40, 3, 2))
    attributes = rng.uniform(-3, 3, (40, 3, 3))
    rows = np.concatenate([corners, attributes], axis=2).reshape(-1, 5).astype("f4")
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_a")]).render()
    return fbo
