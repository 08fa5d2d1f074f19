"""The resolve of a 4x image into a 1x one, as glBlitFramebuffer does it on llvmpipe (notes/llvmpipe-msaa.md
section 7, no mismatch): sample counts differ, so lp_blit hands it to u_blitter, which draws a rectangle with a
resolve fragment shader through llvmpipe itself, one fragment per destination pixel.

- colour (u_simple_shaders.c util_make_fs_msaa_resolve): the four texels fetched as floats (an 8-bit value as
  k * float32(1/255)), summed in sample order in float32, times 0.25, then stored as a fragment output of the
  destination's format is;
- depth (util_make_fs_blit_msaa_depth): no average, sample 0, fetched as a float (z24 * float32(1/0xffffff))
  and written as the fragment's depth: round_half_even(float32(z * 0xffffff)). The round trip is not the
  identity: it adds 1 to 31.25% of Z24 values. A 1x image blitted into a 4x one takes the same path the other
  way: every sample gets the pixel's colour, and its Z24 round-tripped (measured)."""
import numpy as np

from .pixel_formats import DEPTH_MAX

_QUARTER = np.float32(0.25)
_TEXEL_OF_Z24 = np.float32(1.0 / DEPTH_MAX)
_Z24_SCALE = np.float32(DEPTH_MAX)


def resolved_colour(texels):
    """The average of (height, width, 4 samples, components) float32 texels, as the resolve shader sums them."""
    total = texels[:, :, 0]
    with np.errstate(over="ignore", invalid="ignore"):     # infinities and NaNs, as the shader makes them
        for s in range(1, texels.shape[2]):
            total = total + texels[:, :, s]
        return total * _QUARTER


def resolved_z24(z24):
    """The Z24 values the blitter's depth shader writes for (height, width, samples) Z24 samples: sample 0's,
    round-tripped."""
    depth = np.minimum(z24[:, :, 0].astype(np.float32) * _TEXEL_OF_Z24, np.float32(1.0))
    return np.rint(depth * _Z24_SCALE).astype(np.uint32)
