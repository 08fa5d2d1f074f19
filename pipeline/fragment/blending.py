"""Blending into an RGBA8 colour attachment, as llvmpipe blends (notes/llvmpipe-blending.md, measured on 14.4M
values, no mismatch): the fragment colour is converted to bytes first (pixel_formats.pack_unorm8), then each
channel is 8-bit integer arithmetic: a factor is a byte of the source, the stored pixel or the blend colour
(255 - it for the ONE_MINUS_ forms), each term `mul_norm(x, f) = (xf + (xf >> 8) + 128) >> 8`
(lp_bld_arit.c lp_build_mul_norm; ONE and ZERO are exact with it), the terms added or subtracted with
saturation; MIN and MAX ignore the factors (st_atom_blend.c forces them to ONE). RGB uses the RGB factors and
equation, alpha the alpha ones. The colour mask applies afterwards (output_merge.merge).

The state is a run-time argument (state.py's rule: changing the factors needs no new code): int32s, GL's enums
for the factors and equations and the blend colour as packed bytes (moderngl cannot set it: GL's (0, 0, 0, 0)),
then the same state compiled for the 8-bit arithmetic: per channel, each factor as masks choosing one of the
values it can be (a source, stored or constant byte or alpha, SRC_ALPHA_SATURATE's) and a byte it is xor'ed
with (255 for the ONE_MINUS_ forms and ONE), and the equation as masks choosing one result. So the per-pixel
blend has no branches, and loops over a span of pixels vectorize. A second such program is the state as
llvmpipe rewrites it for formats without alpha (alphaless_blending.py)."""
import numpy as np
from numba.extending import register_jitable

from ..api import constants as gl

(RGB_SOURCE, RGB_DESTINATION, ALPHA_SOURCE, ALPHA_DESTINATION, RGB_EQUATION, ALPHA_EQUATION, BLEND_COLOR,
 RGBA8_PROGRAM) = range(8)
FACTORS = {gl.ZERO: "ZERO", gl.ONE: "ONE", gl.SRC_COLOR: "SRC_COLOR", gl.ONE_MINUS_SRC_COLOR: "ONE_MINUS_SRC_COLOR",
           gl.SRC_ALPHA: "SRC_ALPHA", gl.ONE_MINUS_SRC_ALPHA: "ONE_MINUS_SRC_ALPHA", gl.DST_ALPHA: "DST_ALPHA",
           gl.ONE_MINUS_DST_ALPHA: "ONE_MINUS_DST_ALPHA", gl.DST_COLOR: "DST_COLOR",
           gl.ONE_MINUS_DST_COLOR: "ONE_MINUS_DST_COLOR", gl.SRC_ALPHA_SATURATE: "SRC_ALPHA_SATURATE",
           gl.CONSTANT_COLOR: "CONSTANT_COLOR", gl.ONE_MINUS_CONSTANT_COLOR: "ONE_MINUS_CONSTANT_COLOR",
           gl.CONSTANT_ALPHA: "CONSTANT_ALPHA", gl.ONE_MINUS_CONSTANT_ALPHA: "ONE_MINUS_CONSTANT_ALPHA"}
EQUATIONS = {gl.FUNC_ADD: "FUNC_ADD", gl.FUNC_SUBTRACT: "FUNC_SUBTRACT",
             gl.FUNC_REVERSE_SUBTRACT: "FUNC_REVERSE_SUBTRACT", gl.MIN: "MIN", gl.MAX: "MAX"}

# an 8-bit program, per channel: the source factor's masks and xor byte, the destination factor's, the equation's
# masks (in the orders of _VALUES and _RESULTS)
_VALUES = ("source", "source alpha", "stored", "stored alpha", "constant", "constant alpha", "saturate")
_RESULTS = (gl.FUNC_ADD, gl.FUNC_SUBTRACT, gl.FUNC_REVERSE_SUBTRACT, gl.MIN, gl.MAX)
_FACTOR_FIELDS = len(_VALUES) + 1
SOURCE_FACTOR, DESTINATION_FACTOR = 0, _FACTOR_FIELDS      # where a channel's two factors are in its fields
_CHANNEL_FIELDS = 2 * _FACTOR_FIELDS + len(_RESULTS)
PROGRAM_FIELDS = 4 * _CHANNEL_FIELDS
ALPHALESS_PROGRAM = RGBA8_PROGRAM + PROGRAM_FIELDS
BLEND_FIELDS = ALPHALESS_PROGRAM + PROGRAM_FIELDS
# each factor as (the value it takes, xor'ed with): ONE is nothing xor 255, the ONE_MINUS_ forms 255 - value
_FACTOR_VALUES = {gl.ZERO: (None, 0), gl.ONE: (None, 255), gl.SRC_COLOR: ("source", 0),
                  gl.ONE_MINUS_SRC_COLOR: ("source", 255), gl.SRC_ALPHA: ("source alpha", 0),
                  gl.ONE_MINUS_SRC_ALPHA: ("source alpha", 255), gl.DST_COLOR: ("stored", 0),
                  gl.ONE_MINUS_DST_COLOR: ("stored", 255), gl.DST_ALPHA: ("stored alpha", 0),
                  gl.ONE_MINUS_DST_ALPHA: ("stored alpha", 255), gl.CONSTANT_COLOR: ("constant", 0),
                  gl.ONE_MINUS_CONSTANT_COLOR: ("constant", 255), gl.CONSTANT_ALPHA: ("constant alpha", 0),
                  gl.ONE_MINUS_CONSTANT_ALPHA: ("constant alpha", 255), gl.SRC_ALPHA_SATURATE: ("saturate", 0)}


def blend_state(blend_func, blend_equation):
    """The kernels' blend state of moderngl's (checked) blend_func and blend_equation."""
    from .alphaless_blending import alphaless_state
    state = np.zeros(BLEND_FIELDS, np.int32)
    state[RGB_SOURCE:ALPHA_DESTINATION + 1] = blend_func
    state[RGB_EQUATION], state[ALPHA_EQUATION] = blend_equation
    rgb, alpha = (blend_func[0], blend_func[1], blend_equation[0]), (blend_func[2], blend_func[3], blend_equation[1])
    state[RGBA8_PROGRAM:ALPHALESS_PROGRAM] = eight_bit_program(rgb, alpha)
    state[ALPHALESS_PROGRAM:] = eight_bit_program(*(alphaless_state(*rgb),) * 2)
    return state


def eight_bit_program(rgb, alpha):
    """The 8-bit program of (source factor, destination factor, equation) for RGB and for alpha."""
    program = []
    for channel in range(4):
        source, destination, equation = alpha if channel == 3 else rgb
        for code in (source, destination):
            value, xor = _FACTOR_VALUES[code]
            if code == gl.SRC_ALPHA_SATURATE and channel == 3:      # ONE for alpha
                value, xor = None, 255
            program += [-1 if value == name else 0 for name in _VALUES] + [xor]
        program += [-1 if equation == result else 0 for result in _RESULTS]
    return program


@register_jitable
def _channel_fields(state, at):
    return (state[at], state[at + 1], state[at + 2], state[at + 3], state[at + 4], state[at + 5], state[at + 6],
            state[at + 7], state[at + 8], state[at + 9], state[at + 10], state[at + 11], state[at + 12], state[at + 13],
            state[at + 14], state[at + 15], state[at + 16], state[at + 17], state[at + 18], state[at + 19],
            state[at + 20])


@register_jitable
def program_of(state, program):
    """The 8-bit program at state[program:] as values (the blend colour, then each channel's fields), so that a
    loop holds them in registers: an array's elements would be loaded again after every store to the target."""
    return (np.uint32(state[BLEND_COLOR]), _channel_fields(state, program),
            _channel_fields(state, program + _CHANNEL_FIELDS), _channel_fields(state, program + 2 * _CHANNEL_FIELDS),
            _channel_fields(state, program + 3 * _CHANNEL_FIELDS))


@register_jitable
def mul_norm(x, factor):
    product = x * factor
    return (product + (product >> 8) + 128) >> 8


@register_jitable
def factor_byte(fields, at, s, s_alpha, d, d_alpha, k, k_alpha, saturate):
    """The factor whose masks and xor byte are at fields[at:]: the value chosen, xor'ed."""
    return ((s & fields[at]) | (s_alpha & fields[at + 1]) | (d & fields[at + 2]) | (d_alpha & fields[at + 3])
            | (k & fields[at + 4]) | (k_alpha & fields[at + 5]) | (saturate & fields[at + 6])) ^ fields[at + 7]


@register_jitable
def _smaller(a, b):
    return a if a < b else b


@register_jitable
def _larger(a, b):
    return a if a > b else b


@register_jitable
def _blended_channel(fields, s, s_alpha, d, d_alpha, k, k_alpha, saturate):
    ts = mul_norm(s, factor_byte(fields, SOURCE_FACTOR, s, s_alpha, d, d_alpha, k, k_alpha, saturate))
    td = mul_norm(d, factor_byte(fields, DESTINATION_FACTOR, s, s_alpha, d, d_alpha, k, k_alpha, saturate))
    e = 2 * _FACTOR_FIELDS
    return ((_smaller(ts + td, 255) & fields[e]) | (_larger(ts - td, 0) & fields[e + 1])
            | (_larger(td - ts, 0) & fields[e + 2]) | (_smaller(s, d) & fields[e + 3]) | (_larger(s, d) & fields[e + 4]))


@register_jitable
def channel_byte(word, channel):
    return np.int32((np.int64(word) >> (8 * channel)) & 255)


@register_jitable
def _bytes(word):
    return word & 255, (word >> 8) & 255, (word >> 16) & 255, (word >> 24) & 255


@register_jitable(inline="always")
def run_program(stored, packed, program):
    """The packed bytes an 8-bit program (program_of) makes of the fragment's bytes over the stored ones. In
    int32 and written out per channel, and inlined by Numba, so that a loop over pixels vectorizes (LLVM alone
    leaves the calls, and the loop scalar: 30 ns a pixel against 4.5)."""
    s0, s1, s2, s3 = _bytes(np.int32(packed))
    d0, d1, d2, d3 = _bytes(np.int32(stored))
    k0, k1, k2, k3 = _bytes(np.int32(program[0]))
    saturate = _smaller(s3, 255 - d3)
    return np.uint32(_blended_channel(program[1], s0, s3, d0, d3, k0, k3, saturate)
                     | (_blended_channel(program[2], s1, s3, d1, d3, k1, k3, saturate) << 8)
                     | (_blended_channel(program[3], s2, s3, d2, d3, k2, k3, saturate) << 16)
                     | (_blended_channel(program[4], s3, s3, d3, d3, k3, k3, saturate) << 24))


@register_jitable
def blended(stored, packed, blending, program):
    """The packed RGBA8 colour to merge: the fragment's, or with `blending` the fragment's blended with the
    stored pixel's by the RGBA8 program (program_of(state, RGBA8_PROGRAM))."""
    return run_program(stored, packed, program) if blending else packed
