"""llvmpipe's 8-bit (AoS) sampling path, for 'f1' textures with REPEAT or CLAMP_TO_EDGE wraps
(gallivm/lp_bld_sample_aos.c; measured in notes/llvmpipe-sampling-aos.md, 880,640 lookups, no mismatch).
Coordinates become texel indices and 8-bit weights (out of 256) in float32 and int32 arithmetic; texels are
filtered as bytes, rounding at each lerp; the shader gets byte * float32(1/255). Denormal coordinates count
as zero because the stage loops run with DAZ set, as llvmpipe's threads do."""
import numpy as np
from numba.extending import register_jitable

from ..shading.integer import int_of_float, int_wrap
from ..shading.llvmpipe_math import _floor, _rint
from . import texture_state as ts
from .float_path import _BELOW_ONE
from .texel_fetch import level_fields

_256 = np.float32(256.0)


@register_jitable
def nearest_index(s, size, wrap, power_of_two):
    """lp_build_sample_wrap_nearest_int: the texel of normalized coordinate s on an axis of `size` texels."""
    if wrap == ts.REPEAT and not power_of_two:
        f = s - _floor(s)
        f = f if f < _BELOW_ONE else _BELOW_ONE        # also NaN -> the clamp (lp_build_fract_safe)
        return int_of_float(f * np.float32(size))      # truncated
    i = int_of_float(_floor(s * np.float32(size)))      # NaN, inf, |s*W| >= 2**31: INT_MIN
    if wrap == ts.REPEAT:
        return i & (size - 1)
    return min(max(i, 0), size - 1)


@register_jitable
def linear_indices(s, size, wrap, power_of_two):
    """lp_build_sample_wrap_linear_int: the two texels of a linear tap on one axis and the weight of the second
    (0 to 255, out of 256)."""
    if wrap == ts.REPEAT and not power_of_two:          # lp_build_coord_repeat_npot_linear_int
        f = (s - _floor(s)) * np.float32(size) * _256
        u = int_wrap(int_of_float(_rint(f)) - 128)
        weight, i0 = u & 255, u >> 8
        if i0 < 0:
            i0 = size - 1
        i0 = min(i0, size - 1)
        return i0, 0 if i0 == size - 1 else i0 + 1, weight
    u = int_wrap(int_of_float(_rint(s * np.float32(size << 8))) - 128)   # cvtps2dq: ties to even
    weight, i0 = u & 255, u >> 8
    if wrap == ts.REPEAT:
        i0 &= size - 1
        return i0, 0 if i0 == size - 1 else i0 + 1, weight
    inside_low, inside_high = i0 >= 0, i0 < size - 1    # CLAMP_TO_EDGE: both taps clamp to the edge
    c0 = i0 if inside_low else 0
    c0 = c0 if inside_high else size - 1
    return c0, c0 + 1 if inside_low and inside_high else c0, weight


@register_jitable
def lerp(weight, v0, v1):
    """lp_build_lerp on bytes with pmulhrsw: v0 + floor((w * (v1 - v0) + 128) / 256)."""
    return v0 + ((weight * (v1 - v0) + 128) >> 8)


@register_jitable
def _byte(texels, index):
    return np.int64(texels[index])


@register_jitable
def filter_level(texels, ints, level, s, t, linear):
    """The four channels of one level, filtered, as bytes (int64), in order r, g, b, a."""
    offset, width, height = level_fields(ints, level)
    _, width0, height0 = level_fields(ints, 0)
    pot_s, pot_t = width0 & (width0 - 1) == 0, height0 & (height0 - 1) == 0   # the base level's sizes decide
    wrap_s, wrap_t = ints[ts.WRAP_S], ints[ts.WRAP_T]
    if not linear:
        x, y = nearest_index(s, width, wrap_s, pot_s), nearest_index(t, height, wrap_t, pot_t)
        at = offset + (y * width + x) * 4
        return _byte(texels, at), _byte(texels, at + 1), _byte(texels, at + 2), _byte(texels, at + 3)
    x0, x1, ws = linear_indices(s, width, wrap_s, pot_s)
    y0, y1, wt = linear_indices(t, height, wrap_t, pot_t)
    a00, a01 = offset + (y0 * width + x0) * 4, offset + (y0 * width + x1) * 4
    a10, a11 = offset + (y1 * width + x0) * 4, offset + (y1 * width + x1) * 4
    r = lerp(wt, lerp(ws, _byte(texels, a00), _byte(texels, a01)), lerp(ws, _byte(texels, a10), _byte(texels, a11)))
    g = lerp(wt, lerp(ws, _byte(texels, a00 + 1), _byte(texels, a01 + 1)),
             lerp(ws, _byte(texels, a10 + 1), _byte(texels, a11 + 1)))
    b = lerp(wt, lerp(ws, _byte(texels, a00 + 2), _byte(texels, a01 + 2)),
             lerp(ws, _byte(texels, a10 + 2), _byte(texels, a11 + 2)))
    a = lerp(wt, lerp(ws, _byte(texels, a00 + 3), _byte(texels, a01 + 3)),
             lerp(ws, _byte(texels, a10 + 3), _byte(texels, a11 + 3)))
    return r, g, b, a
