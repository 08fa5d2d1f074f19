"""Bytes that change with the last bit of a varying: fract(v * 1000.0) of smooth and noperspective
varyings and of gl_FragCoord.z, on one triangle with w from 1 to 4 (perspective-correct interpolation,
the 1/w reciprocal). One Python source: OpenGL draws its translation. Debug mode must give the same bytes
(tests/unit/compiler/test_debug_mode.py)."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec4, in_v: vec3) -> {"v": vec3, "w": noperspective(vec3)}:
    return in_pos, in_v, in_v


def fragment(v: vec3, w: vec3, gl_FragCoord: vec4) -> vec4:
    return vec4(fract(v * 1000.0), fract(w.x * 977.0) * 0.5 + fract(gl_FragCoord.z * 4096.0) * 0.5)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-0.9, -0.8, 0.3, 1.0, 0.1, 0.2, 0.3), (1.9, -1.8, 0.2, 2.0, 0.7, 0.1, 0.9),
                     (0.4, 3.7, -0.9, 4.0, 0.4, 0.8, 0.05)], "f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f 3f", "in_pos", "in_v")]).render()
    return fbo
