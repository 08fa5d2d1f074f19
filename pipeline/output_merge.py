"""Output merge: the fragment colour converted to UNORM8 as llvmpipe does (lp_bld_conv.c):
round_half_even(float32(c * 255)), saturated to [0, 255]; NaN gives 0. No clamp before the multiply."""
import numpy as np

from .jit import kernel

_255 = np.float32(255.0)


@kernel
def to_unorm8(c):
    v = c * _255
    if not v > 0:  # also NaN
        return np.uint8(0)
    if v >= _255:
        return np.uint8(255)
    return np.uint8(np.rint(v))
