"""Blending into colour attachments without alpha (1 to 3 components of 'f1', 'f2' or 'f4'), as llvmpipe blends
there (notes/llvmpipe-render-targets.md section 5, no mismatch):

- its blend state is rewritten for a destination alpha of one (lp_state_fs.c:4486-4506 force_dst_alpha_one):
  DST_ALPHA -> ONE, ONE_MINUS_DST_ALPHA -> ZERO, on UNORM8 also SRC_ALPHA_SATURATE -> ZERO; then the alpha
  equation and factors are the RGB ones. The source alpha is still the shader's. The channels then blend by
  their format's rules (blending.py's 8-bit ones, float_blending.py's float32 ones, against a stored alpha of 1);
- one component takes lp_build_blend's shortcuts (lp_bld_blend_aos.c:372-375, lp_bld_blend.c:202-244): with
  complementary factors (in Gallium's numbering one is the other's ^ 0x10, ZERO and ONE included), ADD is a
  lerp from the value of the lower-numbered factor's side (on bytes pmulhrsw's rounding, on floats one fma),
  and on floats SUB and REVERSE_SUBTRACT multiply the sum (s + d) by that factor."""
import numpy as np
from numba.extending import register_jitable

from ..api import constants as gl
from ..shading.llvmpipe_math import fused_multiply_add
from .blending import (ALPHALESS_PROGRAM, DESTINATION_FACTOR, RGB_DESTINATION, RGB_EQUATION, RGB_SOURCE,
                       SOURCE_FACTOR, channel_byte, factor_byte, program_of, run_program)
from .float_blending import blended_with, factor_value, factors_of

# Gallium's PIPE_BLENDFACTOR_* of GL's factors (p_defines.h): the ONE_MINUS_ forms are the others | 0x10
_GALLIUM_FACTORS = {gl.ONE: 0x01, gl.SRC_COLOR: 0x02, gl.SRC_ALPHA: 0x03, gl.DST_ALPHA: 0x04, gl.DST_COLOR: 0x05,
                    gl.SRC_ALPHA_SATURATE: 0x06, gl.CONSTANT_COLOR: 0x07, gl.CONSTANT_ALPHA: 0x08, gl.ZERO: 0x11,
                    gl.ONE_MINUS_SRC_COLOR: 0x12, gl.ONE_MINUS_SRC_ALPHA: 0x13, gl.ONE_MINUS_DST_ALPHA: 0x14,
                    gl.ONE_MINUS_DST_COLOR: 0x15, gl.ONE_MINUS_CONSTANT_COLOR: 0x17,
                    gl.ONE_MINUS_CONSTANT_ALPHA: 0x18}
_GL_CODES = np.array(sorted(_GALLIUM_FACTORS), np.int64)
_GALLIUM_CODES = np.array([_GALLIUM_FACTORS[code] for code in sorted(_GALLIUM_FACTORS)], np.int64)


@register_jitable
def _gallium(code):
    for i in range(_GL_CODES.size):
        if _GL_CODES[i] == code:
            return _GALLIUM_CODES[i]
    return 0


def alphaless_state(source, destination, equation):
    """The RGB (source factor, destination factor, equation) as llvmpipe rewrites them for a UNORM8 format without
    alpha (blending.py compiles them into its second 8-bit program)."""
    source, destination = factors_of(equation, source, destination)
    return _for_alpha_one(source, True), _for_alpha_one(destination, True), equation


@register_jitable
def _for_alpha_one(code, unorm):
    """force_dst_alpha_one (lp_state_fs.c:4304-4320)."""
    if code == gl.DST_ALPHA:
        return gl.ONE
    if code == gl.ONE_MINUS_DST_ALPHA:
        return gl.ZERO
    if code == gl.SRC_ALPHA_SATURATE and unorm:
        return gl.ZERO
    return code


@register_jitable
def _factors(state, unorm):
    """The RGB equation and the factors llvmpipe blends an alpha-less target with."""
    equation = state[RGB_EQUATION]
    source, destination = factors_of(equation, state[RGB_SOURCE], state[RGB_DESTINATION])
    return equation, _for_alpha_one(source, unorm), _for_alpha_one(destination, unorm)


@register_jitable
def unorm8_channel(channel, source, stored, n_channels, state):
    """The blended byte of one channel: `source` the fragment's packed bytes (alpha too), `stored` the stored
    ones (packed, alpha 255)."""
    equation, source_factor, destination_factor = _factors(state, True)
    low, high = _gallium(source_factor), _gallium(destination_factor)
    program = program_of(state, ALPHALESS_PROGRAM)
    if n_channels == 1 and equation == gl.FUNC_ADD and high == low ^ 0x10:   # lp_build_lerp on bytes
        s, d = channel_byte(source, 0), channel_byte(stored, 0)
        color = program[0]
        s_alpha, d_alpha = channel_byte(source, 3), channel_byte(stored, 3)
        weight = factor_byte(program[1], SOURCE_FACTOR if low < high else DESTINATION_FACTOR, s, s_alpha, d,
                             d_alpha, channel_byte(color, 0), channel_byte(color, 3), min(s_alpha, 255 - d_alpha))
        v0, v1 = (d, s) if low < high else (s, d)
        weight += weight >> 7                                      # [0, 255] -> [0, 256] (lp_bld_arit.c:1331)
        step = ((weight * ((v1 - v0) << 7) + 0x4000) >> 15) & 0xFF    # pmulhrsw (lp_bld_arit.c:1341-1346)
        return (v0 + step) & 0xFF
    return channel_byte(run_program(stored, source, program), channel)


@register_jitable
def float_channel(channel, s, d, s_alpha, n_channels, state):
    """The blended float32 of one channel: s the fragment's, d the stored value."""
    equation, source_factor, destination_factor = _factors(state, False)
    one = np.float32(1.0)
    low, high = _gallium(source_factor), _gallium(destination_factor)
    if n_channels == 1 and high == low ^ 0x10 and equation in (gl.FUNC_ADD, gl.FUNC_SUBTRACT,
                                                               gl.FUNC_REVERSE_SUBTRACT):
        weight_code = source_factor if low < high else destination_factor
        weight = factor_value(weight_code, 0, s, d, s_alpha, one)
        if equation == gl.FUNC_ADD:                  # lp_build_lerp: lp_build_mad, one fma on this host
            v0, v1 = (d, s) if low < high else (s, d)
            return fused_multiply_add(weight, v1 - v0, v0)
        total = s + d
        if weight_code != gl.ONE:                    # lp_build_mul's constant ONE
            total = total * weight
        if low < high:
            return total - d if equation == gl.FUNC_SUBTRACT else d - total
        return s - total if equation == gl.FUNC_SUBTRACT else total - s
    return blended_with(channel, s, d, s_alpha, one, source_factor, destination_factor, source_factor,
                        destination_factor, equation, equation)
