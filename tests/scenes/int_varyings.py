"""Flat int varyings (GLSL requires `flat` for them): each triangle carries the provoking vertex's ints,
some of whose bit patterns are float NaNs and denormals (the emulator carries an int varying as the bits of
a float), through clipping at the near plane. Every output byte is a whole number over 255. One Python
source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec4, gl_VertexID: int) -> {"v_code": flat(int), "v_shade": float}:
    code = gl_VertexID * 1000003 + 2139095041          # 0x7F800001 and on: NaN patterns, then wrap-around
    if gl_VertexID % 2 == 1:
        code = gl_VertexID * 37 - 5                       # small ints: denormal patterns, and negatives
    return in_pos, code, float(gl_VertexID) * 0.1


def fragment(v_code: int, v_shade: float) -> vec4:
    return vec4(float((v_code >> 24) & 255), float((v_code >> 16) & 255), float((v_code >> 8) & 255),
                float(v_code & 255)) / 255.0 * 0.5 + vec4(v_shade * 0.0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=False)
    rows = np.array([(-0.9, -0.9, 0.2, 1.0), (0.9, -0.8, 0.5, 1.0), (0.0, 0.9, 0.1, 1.0),
                     (-0.8, 0.2, 1.5, 1.0), (0.7, 0.8, -2.0, 1.0), (0.9, -0.3, 0.3, 1.0),   # crosses the far/near planes
                     (-0.2, -0.6, -0.5, 0.8), (0.6, 0.1, 0.4, 1.2), (-0.7, 0.7, 0.0, 1.0)], "f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f", "in_pos")]).render()
    return fbo
