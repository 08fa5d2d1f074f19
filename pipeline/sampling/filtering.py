"""One filtered lookup in a float sampler's texture: which level and filter a lookup uses, and which of
llvmpipe's two paths computes it (lp_bld_sample_soa.c, lp_build_sample_soa_code): the 8-bit AoS path
(eight_bit.py) or the float SoA path (float_path.py)."""
import numpy as np
from numba.extending import register_jitable

from . import eight_bit, float_path
from . import texture_state as ts

_INV_255 = np.float32(1.0 / 255.0)     # lp_build_unsigned_norm_to_float: float(x) * (float)(1.0 / 255)
_ZERO = np.float32(0.0)


@register_jitable
def integer_lookup(view, s, t):
    """An integer texture's texel at (s, t), unconverted (integer textures filter with NEAREST only); its
    border colour's bits outside it."""
    ints, texels = view.ints, view.texels
    index = float_path.nearest_texel_index(ints, ints[ts.BASE_LEVEL], s, t)
    if index < 0:
        return (np.int64(ints[ts.BORDER_BITS_R]), np.int64(ints[ts.BORDER_BITS_G]), np.int64(ints[ts.BORDER_BITS_B]),
                np.int64(ints[ts.BORDER_BITS_A]))
    return np.int64(texels[index]), np.int64(texels[index + 1]), np.int64(texels[index + 2]), np.int64(texels[index + 3])


@register_jitable
def unorm8(byte):
    """An 8-bit value as the shader reads it."""
    return np.float32(byte) * _INV_255


@register_jitable
def lookup(view, s, t, lod, per_pixel_lod):
    """The four channels (float32, before the swizzle) of a lookup at (s, t) with level of detail `lod`.
    `per_pixel_lod`: the lookup has an explicit lod (textureLod, or any lookup in a vertex shader), which
    takes llvmpipe's 8-bit path only when the min and mag filters are the same."""
    ints = view.ints
    minifying_filter, magnifying_filter = ints[ts.MIN_FILTER], ints[ts.MAG_FILTER]
    level = ints[ts.BASE_LEVEL]
    linear = minifying_filter == ts.LINEAR
    if minifying_filter != magnifying_filter or ints[ts.MIP_FILTER] != ts.MIP_NONE:
        minifying = lod > _ZERO          # GL 3.3 section 3.8.11: lambda > 0 minifies (c = 0)
        linear = (minifying_filter if minifying else magnifying_filter) == ts.LINEAR
    eight_bit_path = ints[ts.EIGHT_BIT] == 1 and (not per_pixel_lod or minifying_filter == magnifying_filter)
    if eight_bit_path:
        r, g, b, a = eight_bit.filter_level(view.texels, ints, level, s, t, linear)
        return unorm8(r), unorm8(g), unorm8(b), unorm8(a)
    return float_path.filter_level(view, level, s, t, linear)
