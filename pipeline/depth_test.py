"""The depth test against a 24-bit unsigned-normalized depth buffer (Z24X8), as llvmpipe converts and
compares (lp_bld_depth.c): z clamped to [0, 1], then round_half_even(float32(z * 0xffffff))."""
import numpy as np

from .jit import kernel

NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS = range(8)
FUNCTIONS = {"0": NEVER, "<": LESS, "==": EQUAL, "<=": LEQUAL, ">": GREATER, "!=": NOTEQUAL, ">=": GEQUAL,
             "1": ALWAYS}
DEPTH_MAX = 0xFFFFFF
_DEPTH_MAX_F = np.float32(DEPTH_MAX)
_ZERO = np.float32(0.0)
_ONE = np.float32(1.0)


@kernel
def to_z24(z):
    z = min(max(z, _ZERO), _ONE)  # min/max order: a NaN z ends as 0 ... see tests/test_depth
    return np.uint32(np.rint(z * _DEPTH_MAX_F))


def clear_value(depth: float) -> int:
    """glClear's depth: lrint(depth * 0xffffff) computed in double (util_pack_z)."""
    return int(np.rint(min(max(float(depth), 0.0), 1.0) * DEPTH_MAX))


@kernel
def passes(function, fragment_z, stored_z):
    if function == LESS:
        return fragment_z < stored_z
    if function == LEQUAL:
        return fragment_z <= stored_z
    if function == GREATER:
        return fragment_z > stored_z
    if function == GEQUAL:
        return fragment_z >= stored_z
    if function == EQUAL:
        return fragment_z == stored_z
    if function == NOTEQUAL:
        return fragment_z != stored_z
    return function == ALWAYS
