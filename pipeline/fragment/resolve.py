"""The resolve of a 4x image into a 1x one, as glBlitFramebuffer does it on llvmpipe (notes/llvmpipe-msaa.md
section 7, no mismatch): sample counts differ, so lp_blit hands it to u_blitter, which draws a rectangle with a
resolve fragment shader through llvmpipe itself, one fragment per destination pixel.

- colour (u_simple_shaders.c util_make_fs_msaa_resolve): the four texels fetched as floats (an 8-bit value as
  k * float32(1/255)), summed in sample order in float32 from 0.0, times 0.25, then stored as a fragment output
  of the destination's format is;
- depth (util_make_fs_blit_msaa_depth): no average, sample 0, fetched as a float (z24 * float32(1/0xffffff))
  and written as the fragment's depth: round_half_even(float32(z * 0xffffff)). The round trip is not the
  identity: it adds 1 to 31.25% of Z24 values. A 1x image blitted into a 4x one takes the same path the other
  way: every sample gets the pixel's colour, and its Z24 round-tripped (measured)."""
import numpy as np

from .pixel_formats import DEPTH_MAX

_QUARTER = np.float32(0.25)
_SMALLEST_NORMAL = np.finfo(np.float32).tiny
_TEXEL_OF_Z24 = np.float32(1.0 / DEPTH_MAX)
_Z24_SCALE = np.float32(DEPTH_MAX)


def resolved_colour(texels):
    """The average of (height, width, 4 samples, components) float32 texels, as the resolve shader sums them:
    from +0.0 (so four -0.0 samples resolve to +0.0), under the DAZ and FTZ llvmpipe's shaders run with."""
    total = np.zeros(texels.shape[:2] + texels.shape[3:], np.float32)
    with np.errstate(over="ignore", invalid="ignore"):     # infinities and NaNs, as the shader makes them
        for s in range(texels.shape[2]):
            total = _flushed(total + _flushed(texels[:, :, s]))
        return _flushed(total * _QUARTER)


def _flushed(values):
    """Denormals as zeros of their sign (x86 DAZ for operands, FTZ for results)."""
    return np.where(np.abs(values) < _SMALLEST_NORMAL, np.copysign(np.float32(0.0), values), values).astype(np.float32)


def resolved_z24(z24):
    """The Z24 values the blitter's depth shader writes for (height, width, samples) Z24 samples: sample 0's,
    round-tripped."""
    depth = np.minimum(z24[:, :, 0].astype(np.float32) * _TEXEL_OF_Z24, np.float32(1.0))
    return np.rint(depth * _Z24_SCALE).astype(np.uint32)
