"""Output merge: the fragment colour converted to UNORM8 as llvmpipe does (lp_bld_conv.c):
round_half_even(float32(c * 255)), saturated to [0, 255]; NaN gives 0. No clamp before the multiply.
The four bytes are written as one little-endian uint32 (R in the low byte), under the colour mask."""
import sys
from functools import lru_cache

import numpy as np

from .jit import kernel

assert sys.byteorder == "little", "the colour buffer is written as packed little-endian RGBA"

_255 = np.float32(255.0)
_ZERO = np.float32(0.0)


@kernel
def to_unorm8(c):
    v = c * _255
    v = v if v > _ZERO else _ZERO  # also NaN -> 0
    v = v if v < _255 else _255
    return np.uint32(np.rint(v))


@kernel
def pack_unorm8(color):
    """A vec4 colour as packed RGBA8."""
    return (to_unorm8(color.x) | (to_unorm8(color.y) << np.uint32(8)) | (to_unorm8(color.z) << np.uint32(16))
            | (to_unorm8(color.w) << np.uint32(24)))


@lru_cache(maxsize=16)
def write_mask(color_mask):
    """The colour mask (r, g, b, a booleans) as a uint32 bit mask over packed RGBA8."""
    return np.uint32(sum(0xFF << (8 * c) for c in range(4) if color_mask[c]))


@kernel
def merge(old, packed, mask):
    return packed if mask == np.uint32(0xFFFFFFFF) else (old & ~mask) | (packed & mask)
