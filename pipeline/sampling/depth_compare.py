"""Depth comparison: a shadow sampler's lookup in a depth texture (lp_bld_sample_soa.c
lp_build_sample_comparefunc and lp_build_masklerp2d; measured in notes/llvmpipe-sampling-cube-array-3d-shadow.md
section 2.2, 1.6M lookups, no mismatch). Every tap is compared with the reference first, `reference FUNC
texel`; NEAREST gives 1.0 or 0.0, LINEAR weighs the passing taps. Always the float path."""
import numpy as np
from numba.extending import register_jitable

from . import texture_state as ts
from .float_path import _maxps, _minps, lerp, power_of_two, taps, texel
from .texel_fetch import level_fields

_ZERO = np.float32(0.0)
_ONE = np.float32(1.0)


@register_jitable
def clamped_reference(reference):
    """A unorm depth format's reference is clamped to [0, 1] first: max(min(ref, 1), 0), so NaN gives 1."""
    return _maxps(_minps(reference, _ONE), _ZERO)


@register_jitable
def passes(function, reference, depth):
    """GL 3.3 section 3.8.16's comparison; ordered compares but NOTEQUAL, which is unordered."""
    if function == ts.LESS:
        return reference < depth
    if function == ts.LEQUAL:
        return reference <= depth
    if function == ts.GREATER:
        return reference > depth
    if function == ts.GEQUAL:
        return reference >= depth
    if function == ts.EQUAL:
        return reference == depth
    if function == ts.NOTEQUAL:
        return not reference == depth
    return function == ts.ALWAYS


@register_jitable
def _weight(passed, weight):
    return weight if passed else _ZERO


@register_jitable
def filter_level(view, level, s, t, reference, linear, offset_s, offset_t):
    """The comparison at (s, t) of one level: the texel's result (1.0 or 0.0), or for LINEAR each pair of
    results along s as (m1 ? fs : 0) + (m0 ? 1 - fs : 0), then fma(ft, v1 - v0, v0) (masklerp2d); border
    texels are compared too; (offset_s, offset_t) a texel offset."""
    ints = view.ints
    function = ints[ts.COMPARE]
    offset, width, height = level_fields(ints, level)
    _, width0, height0 = level_fields(ints, 0)
    x0, x1, fs = taps(s, width, ints[ts.WRAP_S], power_of_two(width0), linear, offset_s)
    y0, y1, ft = taps(t, height, ints[ts.WRAP_T], power_of_two(height0), linear, offset_t)
    m00 = passes(function, reference, texel(view, offset, width, height, x0, y0, 0))
    if not linear:
        return _ONE if m00 else _ZERO
    m01 = passes(function, reference, texel(view, offset, width, height, x1, y0, 0))
    m10 = passes(function, reference, texel(view, offset, width, height, x0, y1, 0))
    m11 = passes(function, reference, texel(view, offset, width, height, x1, y1, 0))
    rest = _ONE - fs
    v0 = _weight(m01, fs) + _weight(m00, rest)
    v1 = _weight(m11, fs) + _weight(m10, rest)
    return lerp(ft, v0, v1)
