"""A minimal program whose fragment shader is straight-line (shaded over spans)."""
from pipeline.glsl import *


def vertex(in_pos: vec2, in_value: float, *, offset: float) -> {"v_value": float}:
    return vec4(in_pos, 0.0, 1.0), in_value + offset


def fragment(v_value: float, gl_FragCoord: vec4, *, gain: float) -> vec4:
    return vec4(v_value * gain, gl_FragCoord.x, 0.0, 1.0)
