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
from .float_path import _BELOW_ONE, power_of_two
from .texel_fetch import image_offset, level_depth, level_fields

_256 = np.float32(256.0)


@register_jitable
def nearest_index(s, size, wrap, power_of_two, offset):
    """lp_build_sample_wrap_nearest_int: the texel of normalized coordinate s on an axis of `size` texels. A
    texel offset (0 without) is an int add after the floor, or offset / size added to s for REPEAT on other
    sizes (notes/llvmpipe-texel-offsets.md section 3)."""
    if wrap == ts.REPEAT and not power_of_two:
        if offset != 0:
            s = s + np.float32(offset) / np.float32(size)
        f = s - _floor(s)
        f = f if f < _BELOW_ONE else _BELOW_ONE        # also NaN -> the clamp (lp_build_fract_safe)
        return int_of_float(f * np.float32(size))      # truncated
    i = int_of_float(_floor(s * np.float32(size)))      # NaN, inf, |s*W| >= 2**31: INT_MIN
    if offset != 0:
        i = int_wrap(i + offset)
    if wrap == ts.REPEAT:
        return i & (size - 1)
    return min(max(i, 0), size - 1)


@register_jitable
def linear_indices(s, size, wrap, power_of_two, offset):
    """lp_build_sample_wrap_linear_int: the two texels of a linear tap on one axis and the weight of the second
    (0 to 255, out of 256); an offset moves the texels (an int add), not the weight."""
    if wrap == ts.REPEAT and not power_of_two:          # lp_build_coord_repeat_npot_linear_int
        if offset != 0:
            s = s + np.float32(offset) / np.float32(size)
        f = (s - _floor(s)) * np.float32(size) * _256
        u = int_wrap(int_of_float(_rint(f)) - 128)
        weight, i0 = u & 255, u >> 8
        if i0 < 0:
            i0 = size - 1
        i0 = min(i0, size - 1)
        return i0, 0 if i0 == size - 1 else i0 + 1, weight
    u = int_wrap(int_of_float(_rint(s * np.float32(size << 8))) - 128)   # cvtps2dq: ties to even
    weight, i0 = u & 255, u >> 8
    if offset != 0:
        i0 = int_wrap(i0 + offset)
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
def filter_level(texels, ints, level, image, s, t, linear, offset_s, offset_t):
    """The four channels of image `image` (an array's layer, a cube's face; 0 in 2D) of one level, filtered, as
    bytes (int64), in order r, g, b, a; with a texel offset (offset_s, offset_t)."""
    offset, width, height = image_offset(ints, level, image)
    _, width0, height0 = level_fields(ints, 0)
    pot_s, pot_t = power_of_two(width0), power_of_two(height0)   # the base level's sizes decide
    wrap_s, wrap_t = ints[ts.WRAP_S], ints[ts.WRAP_T]
    if not linear:
        x, y = nearest_index(s, width, wrap_s, pot_s, offset_s), nearest_index(t, height, wrap_t, pot_t, offset_t)
        at = offset + (y * width + x) * 4
        return _byte(texels, at), _byte(texels, at + 1), _byte(texels, at + 2), _byte(texels, at + 3)
    return _bilinear(texels, offset, width, linear_indices(s, width, wrap_s, pot_s, offset_s),
                     linear_indices(t, height, wrap_t, pot_t, offset_t))


@register_jitable(inline="always")
def _bilinear(texels, offset, width, s_taps, t_taps):
    x0, x1, ws = s_taps
    y0, y1, wt = t_taps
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


@register_jitable
def filter_volume(texels, ints, level, s, t, r, linear, offsets):
    """One level of a 3D texture, as bytes: the texel of (s, t, r), or the bilinear byte lerps on slices z0 and
    z1 and then the lerp between them with r's 8-bit weight (lp_bld_sample_aos.c lp_build_reduce_filter_3d)."""
    offset, width, height = level_fields(ints, level)
    depth = level_depth(ints, level)
    _, width0, height0 = level_fields(ints, 0)
    pot_s, pot_t, pot_r = power_of_two(width0), power_of_two(height0), power_of_two(level_depth(ints, 0))
    wrap_s, wrap_t, wrap_r = ints[ts.WRAP_S], ints[ts.WRAP_T], ints[ts.WRAP_R]
    plane = width * height * 4
    offset_s, offset_t, offset_r = offsets
    if not linear:
        x, y = nearest_index(s, width, wrap_s, pot_s, offset_s), nearest_index(t, height, wrap_t, pot_t, offset_t)
        at = offset + nearest_index(r, depth, wrap_r, pot_r, offset_r) * plane + (y * width + x) * 4
        return _byte(texels, at), _byte(texels, at + 1), _byte(texels, at + 2), _byte(texels, at + 3)
    s_taps = linear_indices(s, width, wrap_s, pot_s, offset_s)
    t_taps = linear_indices(t, height, wrap_t, pot_t, offset_t)
    z0, z1, wr = linear_indices(r, depth, wrap_r, pot_r, offset_r)
    r0, g0, b0, a0 = _bilinear(texels, offset + z0 * plane, width, s_taps, t_taps)
    r1, g1, b1, a1 = _bilinear(texels, offset + z1 * plane, width, s_taps, t_taps)
    return lerp(wr, r0, r1), lerp(wr, g0, g1), lerp(wr, b0, b1), lerp(wr, a0, a1)
