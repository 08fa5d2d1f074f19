"""The 32 bits of atan(y, x) and of inverse() of 2x2, 3x3 and 4x4 matrices, one per pixel (floatBitsToInt
into the four bytes), over inputs that cross every quadrant, the axes and near-singular matrices: both
are ports of Mesa's own formulas (nir_atan2; builtin_functions.cpp _inverse_mat2/3/4), so every bit must
agree. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 32)


def vertex(in_pos: vec2, in_a: vec4, in_b: vec4) -> {"v_a": vec4, "v_b": vec4}:
    return vec4(in_pos, 0.0, 1.0), in_a, in_b


def pack(x: float) -> vec4:
    bits = floatBitsToInt(x)
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(v_a: vec4, v_b: vec4, gl_FragCoord: vec4) -> vec4:
    column, row = int(gl_FragCoord.x), int(gl_FragCoord.y)
    which, k = column // 16, row % 4
    if which == 0:
        return pack(atan(v_a.y, v_a.x) if row % 2 == 0 else atan(v_b.z - 0.5, v_a.w))
    if which == 1:
        return pack(inverse(mat2(v_a.xy, v_b.zw))[k % 2][k // 2])
    if which == 2:
        m3 = inverse(mat3(v_a.xyz, v_b.xyz, vec3(v_a.w, v_b.w, 0.5)))
        return pack(m3[k % 3][(k + column) % 3])
    m4 = inverse(mat4(v_a, v_b, v_a.wzyx * 0.5, vec4(v_b.yx, 1.0, v_a.z)))
    return pack(m4[k][column % 4])


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, -2.0, -1.5, 0.3, 1.1, 0.2, -0.7, 1.9, 0.4),
                     (1, -1, 1.5, -2.0, -0.9, 0.6, -1.2, 0.8, 0.1, 2.2),
                     (1, 1, 2.5, 1.0, 1.7, -0.4, 0.9, -1.1, -0.6, -1.3),
                     (-1, 1, -1.0, 2.0, -0.2, -1.8, 1.4, 1.6, 0.7, 0.05)], "f4")
    quad = rows[[0, 1, 2, 0, 2, 3]]
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(quad.tobytes()), "2f 4f 4f", "in_pos", "in_a", "in_b")]).render()
    return fbo
