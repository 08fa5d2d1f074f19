"""Writes to part of a vector or matrix, as GLSL allows them (section 5.8): a component (`c.x = ...`), a
swizzle (`c.zy = ...`), an element by a computed index (`c[i] = ...`), a matrix column (`m[1] = ...`), an
element of a column (`m[2][i] = ...`), a swizzle of a column, augmented (`c.w *= 0.5`), in the shader and in
a helper (whose parameter GLSL copies in), and a fragment shader assigning to its varying (GLSL's inputs are
read-only: the translation copies it). One Python source: OpenGL draws its translation."""
import numpy as np
from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer


def vertex(in_pos: vec2, in_v: vec3) -> {"v": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_v


def brighten(c, k: int):
    c[k] = c[k] * 0.5 + 0.5
    return c


def fragment(v: vec3, gl_FragCoord: vec4) -> vec4:
    c = vec4(v, 1.0)
    c.x = 0.25
    c.zy = v.xy
    c.w *= 0.5
    c.xy += vec2(0.125, 0.0625)
    i = int(gl_FragCoord.x) % 3
    c[i] = fract(v.z * 7.0)
    m = mat3(1.0)
    m[1] = v
    m[2][i] = 0.75
    m[0].yz = vec2(0.3, 0.6)
    m = m + outerProduct(v, c.xyz) * 0.25
    v = v * 0.5
    return vec4(brighten(m * c.xyz, i), c.w) * 0.5 + vec4(brighten(v, 2), 0.0)


def render(ctx):
    fbo = framebuffer(ctx, (32, 24))
    prog = program_pair(ctx, python=(vertex, fragment))
    rows = np.array([(-0.9, -0.8, 0.1, 0.2, 0.3), (0.95, -0.9, 0.7, 0.1, 0.9), (0.1, 0.93, 0.4, 0.8, 0.05)], "f4")
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_v")]).render()
    return fbo
