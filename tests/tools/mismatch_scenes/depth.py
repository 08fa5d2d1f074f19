"""Differs in depth: two quads, shade 0.25 at z = -0.5 then shade 0.75 at z = 0.5; OpenGL's vertex shader
negates z, so there the second quad is in front."""
from _differing import FRAGMENT_GLSL, SIZE, draw_quad, fragment, framebuffer, pair, vertex


VERTEX_GLSL = """#version 330
in vec3 in_pos;
in float in_shade;
out float v_shade;
void main() {
    gl_Position = vec4(in_pos.xy, -in_pos.z, 1.0);
    v_shade = in_shade;
}
"""


def render(ctx):
    fbo = framebuffer(ctx)
    program = pair(ctx, vertex, fragment, VERTEX_GLSL, FRAGMENT_GLSL)
    draw_quad(ctx, program, z=-0.5, shade=0.25)
    draw_quad(ctx, program, z=0.5, shade=0.75)
    return fbo
