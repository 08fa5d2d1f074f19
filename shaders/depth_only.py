"""Depth only: the position to clip space (mvp) and a constant colour, for passes that keep only the depth
(a shadow map drawn from the light, a depth pre-pass). Twin of glsl_reference/depth_only.vert and .frag."""
from pipeline.glsl import *


def vertex(in_pos: vec3, *, mvp: mat4) -> {}:
    return mvp * vec4(in_pos, 1.0)


def fragment() -> vec4:
    return vec4(1.0)
