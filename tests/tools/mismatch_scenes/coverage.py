"""Differs in coverage: OpenGL's vertex shader moves the quad's right edge from x = 8 to x = 9 (window)."""
from _differing import FRAGMENT_GLSL, SIZE, draw_quad, fragment, framebuffer, pair, vertex


VERTEX_GLSL = """#version 330
in vec3 in_pos;
in float in_shade;
out float v_shade;
void main() {
    gl_Position = vec4(in_pos.x > -0.5 ? in_pos.x + 0.125 : in_pos.x, in_pos.yz, 1.0);
    v_shade = in_shade;
}
"""


def render(ctx):
    fbo = framebuffer(ctx)
    draw_quad(ctx, pair(ctx, vertex, fragment, VERTEX_GLSL, FRAGMENT_GLSL), corners=((-1, -1), (0, 1)))
    return fbo
