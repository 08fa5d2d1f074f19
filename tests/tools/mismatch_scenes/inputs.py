"""Differs in the fragment shader's input: the Python vertex shader hands on the next float after in_shade
(1 ulp more), and both fragment shaders magnify that into a byte difference."""
from pipeline.glsl import *

from _differing import SIZE, VERTEX_GLSL, draw_quad, framebuffer, pair


def vertex(in_pos: vec3, in_shade: float) -> {"gl_Position": vec4, "v_shade": float}:
    return vec4(in_pos, 1.0), intBitsToFloat(floatBitsToInt(in_shade) + 1)


def fragment(v_shade: float) -> vec4:
    return vec4(fract(v_shade * 1000000.0), 0.25, 0.75, 1.0)


FRAGMENT_GLSL = """#version 330
in float v_shade;
out vec4 f_color;
void main() {
    f_color = vec4(fract(v_shade * 1000000.0), 0.25, 0.75, 1.0);
}
"""


def render(ctx):
    fbo = framebuffer(ctx)
    draw_quad(ctx, pair(ctx, vertex, fragment, VERTEX_GLSL, FRAGMENT_GLSL))
    return fbo
