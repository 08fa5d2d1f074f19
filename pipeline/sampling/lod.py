"""The level of detail of a lookup and the mip levels it reads, as llvmpipe computes them (gallivm/
lp_bld_sample.c lp_build_rho, lp_build_lod_selector, lp_build_nearest_mip_level and
lp_build_linear_mip_levels, Mesa 22.3.6; measured bit for bit on 1,933,312 lookups in
notes/llvmpipe-derivatives-lod.md section 2). Float32 throughout, with x86's semantics: float to int
truncates and gives INT_MIN for NaN and out-of-range values (cvttps2dq), rounding to an integer is half to
even (cvtps2dq), min(a, b) is `a < b ? a : b` and max(a, b) `a > b ? a : b` (minps, maxps: a NaN `a` gives
`b`), and `x > y` is unordered (lp_build_cmp: true for NaN).

rho is kept squared (GALLIVM_PERF unset: no_rho_approx) and there is no "brilinear" shortcut. A lookup's
levels are (level0, level1, weight, minified): the level(s) to filter, the weight of level1 (mip LINEAR
only, else 0) and whether the lookup is minified (which chooses the min or mag image filter when they
differ)."""
import numpy as np
from numba.extending import register_jitable

from ..shading.integer import floatBitsToInt, intBitsToFloat, int_of_float
from ..shading.llvmpipe_math import _floor, _rint
from . import texture_state as ts
from .float_path import _maxps, _minps
from .texel_fetch import level_depth, level_fields

_ZERO = np.float32(0.0)
_HALF = np.float32(0.5)
_ONE = np.float32(1.0)
_INFINITE_EXPONENT = 128            # the exponent field 255: inf and NaN


@register_jitable
def exponent(x):
    """lp_build_extract_exponent (lp_bld_arit.c:3298): the exponent field of x less 127 (floor(log2 |x|) for a
    normal x; -127 for zero and denormals, 128 for inf and NaN)."""
    return ((floatBitsToInt(x) >> 23) & 255) - 127


@register_jitable
def fast_log2(x):
    """lp_build_fast_log2 (lp_bld_arit.c:3569): float(exponent - 1) + the mantissa as a value in [1, 2), one
    rounded float32 add (low mantissa bits are lost once |exponent - 1| >= 2)."""
    mantissa = intBitsToFloat((floatBitsToInt(x) & 0x7FFFFF) | 0x3F800000)
    return np.float32(exponent(x) - 1) + mantissa


@register_jitable
def _scaled_square(derivative, size):
    scaled = np.float32(derivative) * size
    return scaled * scaled


@register_jitable
def _rho2(ints, dsdx, dtdx, dsdy, dtdy):
    """max(rho_x, rho_y), each (W*ds)^2 + (H*dt)^2 rounded op by op, with the size of the view's base level
    (lp_bld_sample.c:374-375, lp_build_minify of level 0 by first_level); maxps, so a NaN rho_x gives rho_y
    (measured: a NaN-propagating max disagrees with llvmpipe, tests/unit/sampling)."""
    _, width, height = level_fields(ints, ints[ts.BASE_LEVEL])
    width, height = np.float32(width), np.float32(height)
    rho_x = _scaled_square(dsdx, width) + _scaled_square(dtdx, height)
    rho_y = _scaled_square(dsdy, width) + _scaled_square(dtdy, height)
    return _maxps(rho_x, rho_y)


@register_jitable
def quad_rho2(ints, s_tl, t_tl, s_tr, t_tr, s_bl, t_bl):
    """rho^2 of texture() in a fragment shader, one per 2x2 quad, from the coordinates at its top-left (even
    framebuffer x and y), top-right and bottom-left pixels; the bottom-right one is not used
    (lp_bld_sample.c:464-512 with lp_bld_quad.c:122-156). No inf/NaN check on this path."""
    s_tl, t_tl = np.float32(s_tl), np.float32(t_tl)
    return _rho2(ints, np.float32(s_tr) - s_tl, np.float32(t_tr) - t_tl, np.float32(s_bl) - s_tl,
                 np.float32(t_bl) - t_tl)


@register_jitable
def gradient_rho2(ints, dsdx, dtdx, dsdy, dtdy):
    """rho^2 of textureGrad, per pixel, from its dPdx = (dsdx, dtdx) and dPdy = (dsdy, dtdy); an infinite or
    NaN rho^2 is 0 (lp_bld_sample.c:377-425)."""
    rho2 = _rho2(ints, dsdx, dtdx, dsdy, dtdy)
    return _ZERO if exponent(rho2) == _INFINITE_EXPONENT else rho2    # lp_build_is_inf_or_nan


@register_jitable
def _rho2_volume(ints, dsdx, dtdx, drdx, dsdy, dtdy, drdy):
    """A 3D texture's: ((W*ds)^2 + (H*dt)^2) + (D*dr)^2 per axis, D the base level's depth
    (lp_bld_sample.c:456-500)."""
    level = ints[ts.BASE_LEVEL]
    _, width, height = level_fields(ints, level)
    width, height, depth = np.float32(width), np.float32(height), np.float32(level_depth(ints, level))
    rho_x = _scaled_square(dsdx, width) + _scaled_square(dtdx, height) + _scaled_square(drdx, depth)
    rho_y = _scaled_square(dsdy, width) + _scaled_square(dtdy, height) + _scaled_square(drdy, depth)
    return _maxps(rho_x, rho_y)


@register_jitable
def volume_quad_rho2(ints, p0, p1, p2):
    """quad_rho2 of a 3D texture, from the (s, t, r) of lanes 0, 1 and 2."""
    s0, t0, r0 = p0
    s1, t1, r1 = p1
    s2, t2, r2 = p2
    return _rho2_volume(ints, np.float32(s1) - s0, np.float32(t1) - t0, np.float32(r1) - r0,
                        np.float32(s2) - s0, np.float32(t2) - t0, np.float32(r2) - r0)


@register_jitable
def volume_gradient_rho2(ints, dx, dy):
    """gradient_rho2 of a 3D texture, from dPdx and dPdy as (s, t, r)."""
    rho2 = _rho2_volume(ints, dx[0], dx[1], dx[2], dy[0], dy[1], dy[2])
    return _ZERO if exponent(rho2) == _INFINITE_EXPONENT else rho2


@register_jitable
def _clamp_level(level, first, last):
    """lp_build_clamp on ints: min with last, then max with first."""
    return max(min(level, last), first)


@register_jitable
def levels_of_lod(ints, lod):
    """The levels of a float lod, after biases and clamps (lp_bld_sample.c:982-1004 and 1017-1122)."""
    first, last = np.int64(ints[ts.BASE_LEVEL]), np.int64(ints[ts.LAST_LEVEL])
    minified = not lod <= _ZERO                                # unordered: NaN minifies
    mip_filter = ints[ts.MIP_FILTER]
    if mip_filter == ts.MIP_NONE:
        return first, first, _ZERO, minified
    if mip_filter == ts.MIP_NEAREST:                          # lp_build_iround: cvtps2dq, ties to even
        level = _clamp_level(int_of_float(_rint(lod)) + first, first, last)
        return level, level, _ZERO, minified
    floor = _floor(lod)                                       # lp_build_ifloor_fract
    weight = lod - floor
    level0 = int_of_float(floor) + first
    level1 = level0 + 1
    if level0 < first:
        level0, level1, weight = first, first, _ZERO
    if level0 >= last:
        level0, level1, weight = last, last, _ZERO
    return level0, level1, weight, minified


@register_jitable
def _adjusted_lod(ints, floats, lod):
    """The sampler's bias, then its max and min lod where they apply (lp_bld_sample.c:936-974)."""
    bias = floats[ts.LOD_BIAS]
    if bias != _ZERO:
        lod = lod + bias
    if ints[ts.APPLY_MAX_LOD]:
        lod = _minps(lod, floats[ts.MAX_LOD])
    if ints[ts.APPLY_MIN_LOD]:
        lod = _maxps(lod, floats[ts.MIN_LOD])
    return lod


@register_jitable
def _derived_levels(ints, floats, rho2, shader_bias, biased):
    if ints[ts.MIN_MAX_LOD_EQUAL]:                            # lp_bld_sample.c:847-856
        return levels_of_lod(ints, floats[ts.MIN_LOD])
    mip_filter = ints[ts.MIP_FILTER]
    if not biased and floats[ts.LOD_BIAS] == _ZERO and not ints[ts.APPLY_MAX_LOD] and \
            not ints[ts.APPLY_MIN_LOD] and mip_filter != ts.MIP_LINEAR:
        # the special case without adjustments after the log2 (lp_bld_sample.c:877-903): the level is
        # (exponent + 1) >> 1 (lp_build_ilog2_sqrt), which differs from rounding 0.5*log2 at rho^2 = 2^(4k+1)
        first, last = np.int64(ints[ts.BASE_LEVEL]), np.int64(ints[ts.LAST_LEVEL])
        minified = not rho2 <= _ONE
        if mip_filter == ts.MIP_NONE:
            return first, first, _ZERO, minified
        level = _clamp_level(((exponent(rho2) + 1) >> 1) + first, first, last)
        return level, level, _ZERO, minified
    lod = fast_log2(rho2) * _HALF                             # log2(rho) = 0.5 * log2(rho^2)
    if biased:
        lod = lod + shader_bias
    return levels_of_lod(ints, _adjusted_lod(ints, floats, lod))


@register_jitable
def implicit_levels(ints, floats, rho2):
    """The levels of texture() in a fragment shader (rho2 from quad_rho2) and of textureGrad (from
    gradient_rho2)."""
    return _derived_levels(ints, floats, rho2, _ZERO, False)


@register_jitable
def biased_levels(ints, floats, rho2, bias):
    """The levels of texture(s, p, bias) in a fragment shader: the quad's rho^2 plus the pixel's bias."""
    return _derived_levels(ints, floats, rho2, np.float32(bias), True)


@register_jitable
def explicit_levels(ints, floats, lod):
    """The levels of textureLod, and of lookups in a vertex shader (lod 0)."""
    if ints[ts.MIN_MAX_LOD_EQUAL]:
        return levels_of_lod(ints, floats[ts.MIN_LOD])
    return levels_of_lod(ints, _adjusted_lod(ints, floats, np.float32(lod)))
