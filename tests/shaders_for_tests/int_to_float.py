"""An int next to a float: GLSL converts the int to float, so the arithmetic stays float32."""
from pipeline.glsl import *


def vertex(in_pos: vec2) -> {"v_x": float}:
    return vec4(in_pos, 0.0, 1.0), in_pos.x


def fragment(v_x: float, *, count: int) -> vec4:
    step_size = v_x / 3.0
    total = 0.0
    for i in range(count):
        total += step_size * i
    return vec4(total, step_size * count, 0.0, 1.0)
