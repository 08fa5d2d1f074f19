"""Output merge: the packed RGBA8 fragment colour (pixel_formats.pack_unorm8) written over the stored one
under the colour mask."""
from functools import lru_cache

import numpy as np

from ..kernels.jit import kernel


@lru_cache(maxsize=16)
def write_mask(color_mask):
    """The colour mask (r, g, b, a booleans) as a uint32 bit mask over packed RGBA8."""
    return np.uint32(sum(0xFF << (8 * c) for c in range(4) if color_mask[c]))


@kernel
def merge(old, packed, mask):
    return packed if mask == np.uint32(0xFFFFFFFF) else (old & ~mask) | (packed & mask)
