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
    # lp_build_clamp: min(z, 1) then max(z, 0), as x86 minps/maxps: a NaN z becomes 1 (minps returns its
    # second operand when the first is NaN)
    if not z < _ONE:
        z = _ONE
    if z < _ZERO:
        z = _ZERO
    return np.uint32(np.rint(z * _DEPTH_MAX_F))


def clear_value(depth: float) -> int:
    """glClear's depth: moderngl passes a float32; util_pack_z gives z >= 1 ? 0xffffff : lrint(z * 0xffffff)
    in double."""
    z = float(np.float32(depth))
    return DEPTH_MAX if z >= 1.0 else int(np.rint(max(z, 0.0) * DEPTH_MAX))


def to_float(z24):
    """Depth read back as float: (float)(z * (1.0 / 0xffffff)) in double (u_format_zs.c)."""
    return (z24.astype(np.float64) * (1.0 / DEPTH_MAX)).astype(np.float32)


@kernel
def passes(function, fragment_z, stored_z):
    """The depth test without branches, so that loops over spans vectorize: the functions' codes are GL's
    bit patterns (less = 1, equal = 2, greater = 4, and their unions)."""
    return ((((function & 1) != 0) & (fragment_z < stored_z)) | (((function & 2) != 0) & (fragment_z == stored_z))
            | (((function & 4) != 0) & (fragment_z > stored_z)))
