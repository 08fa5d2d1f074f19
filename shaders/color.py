"""Per-vertex colour, smoothly interpolated: the twin of glsl_reference/color.vert and color.frag."""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_color: vec3, *, mvp: mat4) -> {"v_color": vec3}:
    gl_Position = mvp * vec4(in_pos, 1.0)
    v_color = in_color
    return gl_Position, v_color


def fragment(v_color: vec3) -> vec4:
    return vec4(v_color, 1.0)
