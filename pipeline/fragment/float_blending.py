"""Blending into a float32 colour attachment (RGBA32F and its 1-3 component forms), as llvmpipe blends there
(notes/llvmpipe-blending.md section 4, 4.1M values, no mismatch): float32 arithmetic with separate roundings
(no fma), nothing clamped, under the draw's DAZ/FTZ. A side whose whole factor vector (RGB and alpha) is ZERO
is dropped and one that is all ONE is the value itself (lp_build_mul's constant shortcuts); any other factor is
a real multiply, by 1.0 or 0.0 too. When the source and destination factors are the same (RGB and alpha
alike), ADD and the subtractions are computed as (s op d) * f (lp_bld_blend.c:237-244). MIN and MAX are
minps/maxps and ignore the factors (st_atom_blend.c forces them to ONE). The state is blending.blend_state's;
the blend colour is GL's (0, 0, 0, 0), which moderngl cannot change."""
import numpy as np
from numba.extending import register_jitable

from ..api import constants as gl
from .blending import ALPHA_DESTINATION, ALPHA_EQUATION, ALPHA_SOURCE, RGB_DESTINATION, RGB_EQUATION, RGB_SOURCE

_ZERO_SIDE, _ONE_SIDE, _MIXED_SIDE = 0, 1, 2


@register_jitable
def _side(rgb, alpha):
    """Whether a side's whole factor vector is ZERO or ONE (its term dropped, or the value itself)."""
    if rgb == alpha and rgb == gl.ZERO:
        return _ZERO_SIDE
    if rgb == alpha and rgb == gl.ONE:
        return _ONE_SIDE
    return _MIXED_SIDE


@register_jitable
def factors_of(equation, source, destination):
    """A part's factors: MIN and MAX make them ONE (st_atom_blend.c)."""
    if equation == gl.MIN or equation == gl.MAX:
        return gl.ONE, gl.ONE
    return source, destination


@register_jitable
def factor_value(code, channel, s, d, s_alpha, d_alpha):
    one = np.float32(1.0)
    if code == gl.ZERO:
        return np.float32(0.0)
    if code == gl.ONE:
        return one
    if code == gl.SRC_ALPHA_SATURATE:
        if channel == 3:
            return one
        other = one - d_alpha
        return s_alpha if s_alpha < other else other
    if code == gl.SRC_COLOR or code == gl.ONE_MINUS_SRC_COLOR:
        value = s
    elif code == gl.SRC_ALPHA or code == gl.ONE_MINUS_SRC_ALPHA:
        value = s_alpha
    elif code == gl.DST_COLOR or code == gl.ONE_MINUS_DST_COLOR:
        value = d
    elif code == gl.DST_ALPHA or code == gl.ONE_MINUS_DST_ALPHA:
        value = d_alpha
    else:                               # the constant colour and alpha: GL's blend colour (0, 0, 0, 0)
        value = np.float32(0.0)
    one_minus = code in (gl.ONE_MINUS_SRC_COLOR, gl.ONE_MINUS_SRC_ALPHA, gl.ONE_MINUS_DST_COLOR,
                         gl.ONE_MINUS_DST_ALPHA, gl.ONE_MINUS_CONSTANT_COLOR, gl.ONE_MINUS_CONSTANT_ALPHA)
    return one - value if one_minus else value


@register_jitable
def blended_channel(channel, s, d, s_alpha, d_alpha, state):
    """One channel (3: alpha) of the blended float colour: source s over the stored d."""
    # the factors as llvmpipe gets them: MIN and MAX make their part's ONE (st_atom_blend.c), which the other
    # part's shortcuts see too
    rgb_source, rgb_destination = factors_of(state[RGB_EQUATION], state[RGB_SOURCE], state[RGB_DESTINATION])
    alpha_source, alpha_destination = factors_of(state[ALPHA_EQUATION], state[ALPHA_SOURCE], state[ALPHA_DESTINATION])
    return blended_with(channel, s, d, s_alpha, d_alpha, rgb_source, rgb_destination, alpha_source,
                        alpha_destination, state[RGB_EQUATION], state[ALPHA_EQUATION])


@register_jitable
def blended_with(channel, s, d, s_alpha, d_alpha, rgb_source, rgb_destination, alpha_source, alpha_destination,
                 rgb_equation, alpha_equation):
    """blended_channel with the factors and equations given (as llvmpipe's blend state has them)."""
    alpha = channel == 3
    equation = alpha_equation if alpha else rgb_equation
    if equation == gl.MIN:
        return s if s < d else d
    if equation == gl.MAX:
        return s if s > d else d
    source_factor = alpha_source if alpha else rgb_source
    destination_factor = alpha_destination if alpha else rgb_destination
    source_side = _side(rgb_source, alpha_source)
    destination_side = _side(rgb_destination, alpha_destination)
    zero = np.float32(0.0)
    if rgb_source == rgb_destination and alpha_source == alpha_destination:
        if equation == gl.FUNC_ADD:
            combined = s + d
        elif equation == gl.FUNC_SUBTRACT:
            combined = s - d
        else:
            combined = d - s
        if source_side == _ZERO_SIDE:
            return zero
        if source_side == _ONE_SIDE:
            return combined
        return combined * factor_value(source_factor, channel, s, d, s_alpha, d_alpha)
    ts = s if source_side == _ONE_SIDE else \
        s * factor_value(source_factor, channel, s, d, s_alpha, d_alpha)
    td = d if destination_side == _ONE_SIDE else \
        d * factor_value(destination_factor, channel, s, d, s_alpha, d_alpha)
    no_source, no_destination = source_side == _ZERO_SIDE, destination_side == _ZERO_SIDE
    if equation == gl.FUNC_ADD:
        if no_source:
            return zero if no_destination else td
        return ts if no_destination else ts + td
    if equation == gl.FUNC_SUBTRACT:
        if no_destination:
            return zero if no_source else ts
        return zero - td if no_source else ts - td
    if no_source:
        return zero if no_destination else td
    return zero - ts if no_destination else td - ts
