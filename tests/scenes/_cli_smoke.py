"""Tiny scene for the CLI tests: one red triangle in the bottom half of a
32x32 framebuffer, cleared to (0, 0, 0, 0). GLSL only (no Python shaders), so
it runs on OpenGL contexts; tests point the "emulator" side at moderngl."""

import numpy as np

from pipeline.tools.scene import program_pair

BACKGROUND = (0, 0, 0, 0)
SIZE = (32, 32)

VERTEX = """
#version 330
in vec2 in_pos;
void main() { gl_Position = vec4(in_pos, 0.0, 1.0); }
"""

FRAGMENT = """
#version 330
out vec4 f_color;
void main() { f_color = vec4(1.0, 0.0, 0.0, 1.0); }
"""


def render(ctx):
    prog = program_pair(ctx, glsl=(VERTEX, FRAGMENT))
    vertices = np.array([-0.8, -0.9, 0.8, -0.9, 0.0, -0.2], dtype="f4")
    vbo = ctx.buffer(vertices.tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "in_pos")])
    fbo = ctx.simple_framebuffer(SIZE)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao.render()
    return fbo
