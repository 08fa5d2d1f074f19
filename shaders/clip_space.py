"""Positions given straight in clip space (x, y, z, w) with a per-vertex colour, smoothly interpolated: for
scenes and tests of clipping and rasterization. Twin of glsl_reference/clip_space.vert and .frag."""
from pipeline.glsl import *


def vertex(in_pos: vec4, in_color: vec3) -> {"v_color": vec3}:
    return in_pos, in_color


def fragment(v_color: vec3) -> vec4:
    return vec4(v_color, 1.0)
