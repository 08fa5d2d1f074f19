"""Blending into an RGBA8 colour attachment, as llvmpipe blends (notes/llvmpipe-blending.md, measured on 14.4M
values, no mismatch): the fragment colour is converted to bytes first (pixel_formats.pack_unorm8), then each
channel is 8-bit integer arithmetic: a factor is a byte of the source, the stored pixel or the blend colour
(255 - it for the ONE_MINUS_ forms), each term `mul_norm(x, f) = (xf + (xf >> 8) + 128) >> 8`
(lp_bld_arit.c lp_build_mul_norm; ONE and ZERO are exact with it), the terms added or subtracted with
saturation; MIN and MAX ignore the factors (st_atom_blend.c forces them to ONE). RGB uses the RGB factors and
equation, alpha the alpha ones. The colour mask applies afterwards (output_merge.merge).

The state is a run-time argument (state.py's rule: changing the factors needs no new code): BLEND_FIELDS
int32s, GL's enums for the factors and equations, and the blend colour as packed bytes (moderngl cannot set it:
GL's (0, 0, 0, 0))."""
import numpy as np
from numba.extending import register_jitable

from ..api import constants as gl

(RGB_SOURCE, RGB_DESTINATION, ALPHA_SOURCE, ALPHA_DESTINATION, RGB_EQUATION, ALPHA_EQUATION, BLEND_COLOR,
 BLEND_FIELDS) = range(8)
FACTORS = {gl.ZERO: "ZERO", gl.ONE: "ONE", gl.SRC_COLOR: "SRC_COLOR", gl.ONE_MINUS_SRC_COLOR: "ONE_MINUS_SRC_COLOR",
           gl.SRC_ALPHA: "SRC_ALPHA", gl.ONE_MINUS_SRC_ALPHA: "ONE_MINUS_SRC_ALPHA", gl.DST_ALPHA: "DST_ALPHA",
           gl.ONE_MINUS_DST_ALPHA: "ONE_MINUS_DST_ALPHA", gl.DST_COLOR: "DST_COLOR",
           gl.ONE_MINUS_DST_COLOR: "ONE_MINUS_DST_COLOR", gl.SRC_ALPHA_SATURATE: "SRC_ALPHA_SATURATE",
           gl.CONSTANT_COLOR: "CONSTANT_COLOR", gl.ONE_MINUS_CONSTANT_COLOR: "ONE_MINUS_CONSTANT_COLOR",
           gl.CONSTANT_ALPHA: "CONSTANT_ALPHA", gl.ONE_MINUS_CONSTANT_ALPHA: "ONE_MINUS_CONSTANT_ALPHA"}
EQUATIONS = {gl.FUNC_ADD: "FUNC_ADD", gl.FUNC_SUBTRACT: "FUNC_SUBTRACT",
             gl.FUNC_REVERSE_SUBTRACT: "FUNC_REVERSE_SUBTRACT", gl.MIN: "MIN", gl.MAX: "MAX"}


def blend_state(blend_func, blend_equation):
    """The kernels' blend state of moderngl's (checked) blend_func and blend_equation."""
    state = np.zeros(BLEND_FIELDS, np.int32)
    state[RGB_SOURCE:ALPHA_DESTINATION + 1] = blend_func
    state[RGB_EQUATION], state[ALPHA_EQUATION] = blend_equation
    return state


@register_jitable
def channel_byte(word, channel):
    return np.int64((word >> np.uint32(8 * channel)) & np.uint32(255))


@register_jitable
def mul_norm(x, factor):
    product = x * factor
    return (product + (product >> 8) + 128) >> 8


@register_jitable
def factor_byte(code, channel, source, destination, color):
    """The factor's byte for one channel (3: alpha)."""
    if code == gl.ZERO:
        return 0
    if code == gl.ONE:
        return 255
    if code == gl.SRC_ALPHA_SATURATE:
        return 255 if channel == 3 else min(channel_byte(source, 3), 255 - channel_byte(destination, 3))
    if code == gl.SRC_COLOR or code == gl.ONE_MINUS_SRC_COLOR:
        value = channel_byte(source, channel)
    elif code == gl.SRC_ALPHA or code == gl.ONE_MINUS_SRC_ALPHA:
        value = channel_byte(source, 3)
    elif code == gl.DST_COLOR or code == gl.ONE_MINUS_DST_COLOR:
        value = channel_byte(destination, channel)
    elif code == gl.DST_ALPHA or code == gl.ONE_MINUS_DST_ALPHA:
        value = channel_byte(destination, 3)
    elif code == gl.CONSTANT_COLOR or code == gl.ONE_MINUS_CONSTANT_COLOR:
        value = channel_byte(color, channel)
    else:
        value = channel_byte(color, 3)
    one_minus = code in (gl.ONE_MINUS_SRC_COLOR, gl.ONE_MINUS_SRC_ALPHA, gl.ONE_MINUS_DST_COLOR,
                         gl.ONE_MINUS_DST_ALPHA, gl.ONE_MINUS_CONSTANT_COLOR, gl.ONE_MINUS_CONSTANT_ALPHA)
    return 255 - value if one_minus else value


@register_jitable
def blended_byte(channel, source, destination, color, source_factor, destination_factor, equation):
    s, d = channel_byte(source, channel), channel_byte(destination, channel)
    if equation == gl.MIN:
        return min(s, d)
    if equation == gl.MAX:
        return max(s, d)
    ts = mul_norm(s, factor_byte(source_factor, channel, source, destination, color))
    td = mul_norm(d, factor_byte(destination_factor, channel, source, destination, color))
    if equation == gl.FUNC_ADD:
        return min(ts + td, 255)
    if equation == gl.FUNC_SUBTRACT:
        return max(ts - td, 0)
    return max(td - ts, 0)


@register_jitable
def blended(stored, packed, blending, state):
    """The packed RGBA8 colour to merge: the fragment's, or with `blending` the fragment's blended with the
    stored pixel's."""
    if not blending:
        return packed
    color = np.uint32(state[BLEND_COLOR])
    result = np.uint32(0)
    for channel in range(4):
        alpha = channel == 3
        value = blended_byte(channel, packed, stored, color, state[ALPHA_SOURCE if alpha else RGB_SOURCE],
                         state[ALPHA_DESTINATION if alpha else RGB_DESTINATION],
                         state[ALPHA_EQUATION if alpha else RGB_EQUATION])
        result |= np.uint32(value) << np.uint32(8 * channel)
    return result
