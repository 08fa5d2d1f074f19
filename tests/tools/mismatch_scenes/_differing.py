"""What the mismatch scenes share: a 16x16 RGBA8 framebuffer with depth, and quads drawn with a shader pair
whose Python and GLSL sides differ on purpose (each scene says how), so that `compare --explain` has
differences whose cause is known."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

SIZE = (16, 16)


def framebuffer(ctx):
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE)], ctx.depth_renderbuffer(SIZE))
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    ctx.enable(ctx.DEPTH_TEST)
    return fbo


def draw_quad(ctx, program, corners=((-1, -1), (1, 1)), z=0.0, shade=0.5):
    (x0, y0), (x1, y1) = corners
    rows = [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)]
    data = np.array([(x, y, z, shade) for x, y in rows], np.float32)
    ctx.vertex_array(program, [(ctx.buffer(data.tobytes()), "3f f", "in_pos", "in_shade")]).render()


def pair(ctx, vertex, fragment, vertex_glsl, fragment_glsl):
    return program_pair(ctx, python=(vertex, fragment), glsl=(vertex_glsl, fragment_glsl))


def vertex(in_pos: vec3, in_shade: float) -> {"gl_Position": vec4, "v_shade": float}:
    """The Python twin of VERTEX_GLSL."""
    return vec4(in_pos, 1.0), in_shade


def fragment(v_shade: float) -> vec4:
    """The Python twin of FRAGMENT_GLSL."""
    return vec4(v_shade, 0.25, 0.75, 1.0)


VERTEX_GLSL = """#version 330
in vec3 in_pos;
in float in_shade;
out float v_shade;
void main() {
    gl_Position = vec4(in_pos, 1.0);
    v_shade = in_shade;
}
"""

FRAGMENT_GLSL = """#version 330
in float v_shade;
out vec4 f_color;
void main() {
    f_color = vec4(v_shade, 0.25, 0.75, 1.0);
}
"""
