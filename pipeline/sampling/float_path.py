"""llvmpipe's float (SoA) sampling path (gallivm/lp_bld_sample_soa.c; measured in
notes/llvmpipe-sampling-soa.md, 11,161,600 lookups, no mismatch): every format but the 8-bit path's, and 'f1'
with a border colour. Coordinates are wrapped in float32 (lp_build_sample_wrap_nearest / _linear), texels
decoded to float32 ('f1' byte * float32(1/255), half exactly), a border colour replaces each tap outside the
texture, and the lerps are fused: fma(w, v1 - v0, v0), along x, then y. Denormals read as zero because the
stage loops run with DAZ/FTZ set, as llvmpipe's threads do.

x86 semantics the results depend on: float to int truncates and gives INT_MIN for NaN and out-of-range values
(cvttps2dq, integer.int_of_float); min(a, b) is `a < b ? a : b` (minps: a NaN a gives b); `c < 0` on the
unordered compare is true for NaN."""
import numpy as np
from numba.extending import register_jitable

from ..shading.integer import int_of_float, int_wrap
from ..shading.llvmpipe_math import _floor, fused_multiply_add
from . import texture_state as ts
from .texel_fetch import image_offset, level_depth, level_fields
from .texel_formats import UNORM8, UNORM8_SCALE

_BELOW_ONE = np.float32(0.99999994)    # 0x3F7FFFFF: lp_build_fract_safe's clamp
_HALF = np.float32(0.5)
_ZERO = np.float32(0.0)


@register_jitable
def _minps(a, b):
    return a if a < b else b


@register_jitable
def _maxps(a, b):
    return a if a > b else b


@register_jitable
def nearest_index(u, size, wrap, power_of_two, offset):
    """lp_build_sample_wrap_nearest: (texel, outside) on one axis; `outside` only for CLAMP_TO_BORDER. A texel
    offset (textureOffset; 0 without) is in texels of this level, added where llvmpipe adds it
    (notes/llvmpipe-texel-offsets.md section 2): to the int texel for REPEAT with a power of two and for the
    border, in float before the truncation for CLAMP_TO_EDGE, as offset / size to u for REPEAT otherwise."""
    n = np.float32(size)
    if wrap == ts.REPEAT:
        if power_of_two:
            return int_wrap(int_of_float(_floor(u * n)) + offset) & (size - 1), False
        if offset != 0:
            u = u + np.float32(offset) / n
        return int_of_float(_minps(u - _floor(u), _BELOW_ONE) * n), False
    if wrap == ts.CLAMP_TO_EDGE:                             # truncated, then clamped: NaN and +inf give 0
        return max(min(int_of_float(u * n + np.float32(offset)), size - 1), 0), False
    i = int_wrap(int_of_float(_floor(u * n)) + offset)       # CLAMP_TO_BORDER
    return i, i < 0 or i >= size


@register_jitable
def linear_indices(u, size, wrap, power_of_two, offset):
    """lp_build_sample_wrap_linear: (x0, x1, weight of x1) on one axis; the offset (in texels) always a float
    add, where llvmpipe places it for each wrap."""
    n = np.float32(size)
    f_offset = np.float32(offset)
    if wrap == ts.REPEAT and not power_of_two:               # lp_build_coord_repeat_npot_linear
        if offset != 0:
            u = u + f_offset / n
        c = (u - _floor(u)) * n - _HALF
        negative = not c >= _ZERO                           # unordered: NaN too
        floor = _floor(c)
        x0 = size - 1 if negative else int_of_float(floor)
        return x0, x0 + 1 if x0 != size - 1 else 0, c - floor
    if wrap == ts.CLAMP_TO_EDGE:
        c = _maxps(_minps(u * n + f_offset, n) - _HALF, _ZERO)
        floor = _floor(c)
        x0 = int_of_float(floor)
        return x0, min(x0 + 1, size - 1), c - floor
    if wrap == ts.REPEAT:                                    # a power of two
        c = (u * n - _HALF) + f_offset
    else:                                                    # CLAMP_TO_BORDER: the offset first
        c = (u * n + f_offset) - _HALF
    floor = _floor(c)
    x0 = int_of_float(floor)
    x1 = int_wrap(x0 + 1)
    if wrap == ts.REPEAT:
        return x0 & (size - 1), x1 & (size - 1), c - floor
    return x0, x1, c - floor


@register_jitable
def decode(ints, value):
    """A float texture's stored value as the shader reads it: an 'f1' byte times 1/255 (lp_bld_conv.c)."""
    return np.float32(value) * UNORM8_SCALE if ints[ts.FORMAT] == UNORM8 else np.float32(value)


@register_jitable
def texel(view, offset, width, height, x, y, channel):
    """Channel of texel (x, y) of a level, decoded; the border colour's outside [0, width) x [0, height)."""
    if x < 0 or y < 0 or x >= width or y >= height:
        return view.floats[ts.BORDER_R + channel]
    return decode(view.ints, view.texels[offset + (y * width + x) * 4 + channel])


@register_jitable
def lerp(weight, v0, v1):
    """lp_build_lerp on floats: fma(w, v1 - v0, v0)."""
    return fused_multiply_add(weight, v1 - v0, v0)


@register_jitable
def filter_channel(view, offset, width, height, s_taps, t_taps, linear, channel):
    x0, x1, ws = s_taps
    y0, y1, wt = t_taps
    if not linear:
        return texel(view, offset, width, height, x0, y0, channel)
    top = lerp(ws, texel(view, offset, width, height, x0, y0, channel),
               texel(view, offset, width, height, x1, y0, channel))
    bottom = lerp(ws, texel(view, offset, width, height, x0, y1, channel),
                  texel(view, offset, width, height, x1, y1, channel))
    return lerp(wt, top, bottom)


@register_jitable
def taps(u, size, wrap, power_of_two, linear, offset):
    """(i0, i1, weight) of one axis; a nearest tap is (i, i, 0) with i outside the level where the border
    replaces it."""
    if linear:
        return linear_indices(u, size, wrap, power_of_two, offset)
    i, outside = nearest_index(u, size, wrap, power_of_two, offset)
    i = -1 if outside else i
    return i, i, _ZERO


@register_jitable
def power_of_two(size):
    return size & (size - 1) == 0


@register_jitable
def _filtered(view, offset, width, height, s_taps, t_taps, linear):
    return (filter_channel(view, offset, width, height, s_taps, t_taps, linear, 0),
            filter_channel(view, offset, width, height, s_taps, t_taps, linear, 1),
            filter_channel(view, offset, width, height, s_taps, t_taps, linear, 2),
            filter_channel(view, offset, width, height, s_taps, t_taps, linear, 3))


@register_jitable
def filter_level(view, level, image, s, t, linear, offset_s, offset_t):
    """The four channels (float32) of image `image` (an array's layer, a cube's face; 0 in 2D) of one level,
    filtered, with a texel offset (offset_s, offset_t)."""
    ints = view.ints
    offset, width, height = image_offset(ints, level, image)
    _, width0, height0 = level_fields(ints, 0)            # power of two: the base level's sizes decide
    s_taps = taps(s, width, ints[ts.WRAP_S], power_of_two(width0), linear, offset_s)
    t_taps = taps(t, height, ints[ts.WRAP_T], power_of_two(height0), linear, offset_t)
    return _filtered(view, offset, width, height, s_taps, t_taps, linear)


@register_jitable
def filter_volume(view, level, s, t, r, linear, offsets):
    """The four channels (float32) of one level of a 3D texture, filtered: x, then y on the slices, then
    fma(wr, c1 - c0, c0) between them (lp_bld_sample_soa.c:1678-1745); a slice outside a CLAMP_TO_BORDER r
    has the border colour in every tap."""
    ints = view.ints
    offset, width, height = level_fields(ints, level)
    depth = level_depth(ints, level)
    _, width0, height0 = level_fields(ints, 0)
    s_taps = taps(s, width, ints[ts.WRAP_S], power_of_two(width0), linear, offsets[0])
    t_taps = taps(t, height, ints[ts.WRAP_T], power_of_two(height0), linear, offsets[1])
    z0, z1, weight = taps(r, depth, ints[ts.WRAP_R], power_of_two(level_depth(ints, 0)), linear, offsets[2])
    r0, g0, b0, a0 = _slice(view, offset, width, height, depth, z0, s_taps, t_taps, linear)
    if not linear:
        return r0, g0, b0, a0
    r1, g1, b1, a1 = _slice(view, offset, width, height, depth, z1, s_taps, t_taps, linear)
    return lerp(weight, r0, r1), lerp(weight, g0, g1), lerp(weight, b0, b1), lerp(weight, a0, a1)


@register_jitable
def _slice(view, offset, width, height, depth, z, s_taps, t_taps, linear):
    if z < 0 or z >= depth:            # every tap the border's, still lerped (a NaN weight gives NaN)
        return _filtered(view, offset, 0, 0, s_taps, t_taps, linear)
    return _filtered(view, offset + z * width * height * 4, width, height, s_taps, t_taps, linear)


@register_jitable
def nearest_texel_index(ints, level, s, t, offset_s, offset_t):
    """An integer texture's texel at (s, t) (integer textures filter with NEAREST only), or -1 for the border."""
    offset, width, height = level_fields(ints, level)
    _, width0, height0 = level_fields(ints, 0)
    x, outside_x = nearest_index(s, width, ints[ts.WRAP_S], power_of_two(width0), offset_s)
    y, outside_y = nearest_index(t, height, ints[ts.WRAP_T], power_of_two(height0), offset_t)
    if outside_x or outside_y:
        return -1
    return offset + (y * width + x) * 4
