"""A minimal program whose fragment shader takes a derivative (shaded over 2x2 quads, compiler/quads.py)."""
from pipeline.glsl import *


def vertex(in_pos: vec2, in_value: float, *, offset: float) -> {"v_value": float}:
    return vec4(in_pos, 0.0, 1.0), in_value + offset


def fragment(v_value: float, gl_FragCoord: vec4, gl_FrontFacing: bool, *, gain: float) -> vec4:
    if gl_FrontFacing:
        return vec4(v_value * gain + dFdx(v_value), gl_FragCoord.x, 0.0, 1.0)
    return vec4(0.0)
