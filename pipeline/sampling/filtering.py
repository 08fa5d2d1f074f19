"""One filtered lookup in a float sampler's texture: which levels (lod.py) and filter a lookup uses, and which
of llvmpipe's two paths computes it (lp_bld_sample_soa.c, lp_build_sample_soa_code): the 8-bit AoS path
(eight_bit.py) or the float SoA path (float_path.py).

A lookup is made for one target by `Lookups(<its level filters>)`: the same level, filter and path choice for
every target, with the target's filter of one level. A lookup's `where` is the target's coordinates as its
level filters take them: (s, t, layer) in 2D (layer 0) and in arrays, (s, t, r) in 3D, (face, s, t) on a
cube's face, (s, t, reference) for a depth comparison; then the texel offset (textureOffset; zeros without),
two components, three in 3D, none on a cube. Each lookup kind has its function: lookup (an
explicit lod), lookup_implicit (texture() in a fragment shader), lookup_biased and lookup_gradient."""
from collections import namedtuple

import numpy as np
from numba.extending import register_jitable

from ..shading.integer import int_of_float
from . import cube_map, depth_compare, eight_bit, float_path
from . import texture_state as ts
from .lod import biased_levels, explicit_levels, implicit_levels
from .texel_formats import UNORM8_SCALE

_ZERO = np.float32(0.0)
_256 = np.float32(256.0)


@register_jitable
def integer_lookup(view, s, t, offset_s, offset_t):
    """An integer texture's texel at (s, t) and a texel offset, unconverted (integer textures filter with
    NEAREST only); its border colour's bits outside it."""
    ints, texels = view.ints, view.texels
    index = float_path.nearest_texel_index(ints, ints[ts.BASE_LEVEL], s, t, offset_s, offset_t)
    if index < 0:
        return (np.int64(ints[ts.BORDER_BITS_R]), np.int64(ints[ts.BORDER_BITS_G]), np.int64(ints[ts.BORDER_BITS_B]),
                np.int64(ints[ts.BORDER_BITS_A]))
    return np.int64(texels[index]), np.int64(texels[index + 1]), np.int64(texels[index + 2]), np.int64(texels[index + 3])


@register_jitable
def unorm8(byte):
    """An 8-bit value as the shader reads it."""
    return np.float32(byte) * UNORM8_SCALE


@register_jitable
def _per_pixel_eight_bit(ints):
    """A lookup with a lod per pixel (bias, explicit lod or gradients) takes the 8-bit path only when the min
    and mag image filters are the same (lp_bld_sample_soa.c:3739-3748, num_lods > num_quads)."""
    return ints[ts.EIGHT_BIT] == 1 and ints[ts.MIN_FILTER] == ints[ts.MAG_FILTER]


Lookups = namedtuple("Lookups", "lookup lookup_implicit lookup_biased lookup_gradient")
Lookups.__doc__ = "The four lookup kinds of one target."


def lookups(eight_bit_level, float_level):
    """The lookups of a target whose one-level filters are eight_bit_level(texels, ints, level, where, linear)
    (bytes, int64) and float_level(view, level, where, linear) (float32)."""

    @register_jitable(inline="always")
    def filter_levels(view, where, level0, level1, weight, minified, eight_bit_path):
        """The four channels (float32, before the swizzle) of a lookup whose levels lod.py chose. With different
        min and mag image filters a magnified lookup reads level0 with the mag filter and no mip filter
        (lp_bld_sample_aos.c:1146-1191, lp_bld_sample_soa.c:3010-3052). A mip LINEAR lookup lerps level1 in
        when its weight is above 0 (the second level is fetched only then: a zero weight gives level0 as it is)."""
        ints = view.ints
        minifying_filter, magnifying_filter = ints[ts.MIN_FILTER], ints[ts.MAG_FILTER]
        magnified = minifying_filter != magnifying_filter and not minified
        linear = (magnifying_filter if magnified else minifying_filter) == ts.LINEAR
        mip_linear = ints[ts.MIP_FILTER] == ts.MIP_LINEAR and not magnified
        if eight_bit_path:
            r, g, b, a = eight_bit_level(view.texels, ints, level0, where, linear)
            # lp_bld_sample_aos.c:1004-1006: the weight out of 256, truncated (the weight is in [0, 1) here)
            weight8 = int_of_float(weight * _256) if mip_linear else 0
            if weight8 > 0:
                r1, g1, b1, a1 = eight_bit_level(view.texels, ints, level1, where, linear)
                r, g = eight_bit.lerp(weight8, r, r1), eight_bit.lerp(weight8, g, g1)
                b, a = eight_bit.lerp(weight8, b, b1), eight_bit.lerp(weight8, a, a1)
            return unorm8(r), unorm8(g), unorm8(b), unorm8(a)
        r, g, b, a = float_level(view, level0, where, linear)
        if mip_linear and weight > _ZERO:                   # lp_bld_sample_soa.c:1837-1908: fma(w, c1 - c0, c0)
            r1, g1, b1, a1 = float_level(view, level1, where, linear)
            r, g = float_path.lerp(weight, r, r1), float_path.lerp(weight, g, g1)
            b, a = float_path.lerp(weight, b, b1), float_path.lerp(weight, a, a1)
        return r, g, b, a

    @register_jitable
    def lookup(view, where, lod, per_pixel_lod):
        """A lookup with level of detail `lod`. `per_pixel_lod`: the lookup has an explicit lod (textureLod, or
        any lookup in a vertex shader), which takes llvmpipe's 8-bit path only when the min and mag image
        filters are the same; without it the lod stands for its quad's, and the 8-bit path applies whatever
        the filters."""
        ints = view.ints
        level0, level1, weight, minified = explicit_levels(ints, view.floats, lod)
        eight_bit_path = _per_pixel_eight_bit(ints) if per_pixel_lod else ints[ts.EIGHT_BIT] == 1
        return filter_levels(view, where, level0, level1, weight, minified, eight_bit_path)

    @register_jitable
    def lookup_implicit(view, where, rho2):
        """texture() in a fragment shader, given its quad's rho^2 (lod.quad_rho2): one lod per quad, and the
        8-bit path whatever the filters, each quad choosing between the min and mag filters itself (the 8-bit
        path splits the vector in quads when they differ, lp_bld_sample_soa.c:3808-3990). On the float path
        llvmpipe chooses the filter for 8 pixels (2 quads) at once when they differ; the result here is its
        result where both quads choose the same."""
        ints = view.ints
        level0, level1, weight, minified = implicit_levels(ints, view.floats, rho2)
        return filter_levels(view, where, level0, level1, weight, minified, ints[ts.EIGHT_BIT] == 1)

    @register_jitable
    def lookup_biased(view, where, rho2, bias):
        """texture(s, p, bias) in a fragment shader: its quad's rho^2, then a lod per pixel."""
        ints = view.ints
        level0, level1, weight, minified = biased_levels(ints, view.floats, rho2, bias)
        return filter_levels(view, where, level0, level1, weight, minified, _per_pixel_eight_bit(ints))

    @register_jitable
    def lookup_gradient(view, where, rho2):
        """textureGrad, and a cube's texture() with a mip filter: a lod per pixel from its own rho^2."""
        ints = view.ints
        level0, level1, weight, minified = implicit_levels(ints, view.floats, rho2)
        return filter_levels(view, where, level0, level1, weight, minified, _per_pixel_eight_bit(ints))

    return Lookups(lookup, lookup_implicit, lookup_biased, lookup_gradient)


@register_jitable(inline="always")
def _image_8(texels, ints, level, where, linear):
    s, t, image, offset_s, offset_t = where
    return eight_bit.filter_level(texels, ints, level, image, s, t, linear, offset_s, offset_t)


@register_jitable(inline="always")
def _image_float(view, level, where, linear):
    s, t, image, offset_s, offset_t = where
    return float_path.filter_level(view, level, image, s, t, linear, offset_s, offset_t)


@register_jitable(inline="always")
def _volume_8(texels, ints, level, where, linear):
    s, t, r, offset_s, offset_t, offset_r = where
    return eight_bit.filter_volume(texels, ints, level, s, t, r, linear, (offset_s, offset_t, offset_r))


@register_jitable(inline="always")
def _volume_float(view, level, where, linear):
    s, t, r, offset_s, offset_t, offset_r = where
    return float_path.filter_volume(view, level, s, t, r, linear, (offset_s, offset_t, offset_r))


@register_jitable(inline="always")
def _face_8(texels, ints, level, where, linear):
    face, s, t = where                      # only NEAREST takes the 8-bit path on a seamless cube
    return eight_bit.filter_level(texels, ints, level, face, s, t, False, 0, 0)


@register_jitable(inline="always")
def _face_float(view, level, where, linear):
    face, s, t = where
    return cube_map.filter_level(view, level, face, s, t, linear)


@register_jitable(inline="always")
def _compared(texels, ints, level, where, linear):
    return 0, 0, 0, 0                       # a comparison never takes the 8-bit path (lp_bld_sample_soa.c:3739)


@register_jitable(inline="always")
def _compared_float(view, level, where, linear):
    s, t, reference, offset_s, offset_t = where
    result = depth_compare.filter_level(view, level, s, t, reference, linear, offset_s, offset_t)
    return result, result, result, result


IMAGES = lookups(_image_8, _image_float)          # 2D textures and 2D arrays
VOLUMES = lookups(_volume_8, _volume_float)       # 3D textures
CUBES = lookups(_face_8, _face_float)
SHADOWS = lookups(_compared, _compared_float)     # depth textures compared (sampler2DShadow)
