"""GLSL's 32-bit int arithmetic as llvmpipe computes it, for Python's int operators (which Python and Numba
define otherwise: unbounded or 64-bit, floor division): the compiler (compiler/transform.py) rewrites an
int `a // b` into int_divide(a, b), `a % b` into int_remainder(a, b), `a << n` and `a >> n` into
shift_left and shift_right, and wraps `+`, `-` and `*` with int_wrap, in both modes. `&`, `|`, `^` and `~`
need nothing: on values that fit 32 bits they give the same bits.

A uint is the same 64-bit integer holding 0 to 2**32 - 1, so comparisons need nothing either; its operators
are the uint_ functions. ivecN and uvecN (shading/types.py) apply the same functions to each component.

Measured on llvmpipe (Mesa 22.3.6, notes/llvmpipe-corrections.md): `/` truncates toward zero and gives 0
for a divisor of 0 (lp_bld_nir.c do_int_divide); `%` is an unsigned remainder of the two 32-bit patterns
(Mesa lowers GLSL's `%`, undefined for negative operands, to nir_op_umod), so -7 % 3 is 0, and x % 0 is -1."""
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic, overload, register_jitable

# what the compiler binds: GLSL's meaning of the int and uint operators and conversions
__all__ = ["int_divide", "int_remainder", "int_wrap", "shift_left", "shift_right", "uint_divide", "uint_remainder",
           "uint_wrap", "uint_shift_left", "uint_shift_right", "int_of_float", "uint_of_float"]

_WORD = np.int64(1 << 32)
_SIGN = np.int64(1 << 31)


@register_jitable
def _int32(x):
    """x wrapped to a signed 32-bit value."""
    x = x % _WORD
    return x - _WORD if x >= _SIGN else x


@register_jitable
def int_divide(a, b):
    a, b = np.int64(a), np.int64(b)
    if b == 0:
        return np.int64(0)
    quotient = abs(a) // abs(b)
    return _int32(quotient if (a < 0) == (b < 0) else -quotient)


@register_jitable
def int_remainder(a, b):
    a, b = np.int64(a), np.int64(b)
    if b == 0:
        return np.int64(-1)
    return _int32((a % _WORD) % (b % _WORD))


@register_jitable
def uint_divide(a, b):
    """GLSL's uint `a / b`: a zero divisor gives 0xffffffff (lp_bld_nir.c do_int_divide, unsigned)."""
    a, b = np.int64(a), np.int64(b)
    return np.int64(0xFFFFFFFF) if b == 0 else a // b


@register_jitable
def uint_remainder(a, b):
    """GLSL's uint `a % b`: a zero divisor gives 0xffffffff (do_int_mod)."""
    a, b = np.int64(a), np.int64(b)
    return np.int64(0xFFFFFFFF) if b == 0 else a % b


@register_jitable
def uint_wrap(x):
    """A uint +, -, *, unary - or ~ wrapped to 32 bits; also uint(int), which keeps the bits."""
    return np.int64(x) & np.int64(0xFFFFFFFF)


@register_jitable
def uint_shift_left(a, count):
    return (np.int64(a) << (np.int64(count) & 31)) & np.int64(0xFFFFFFFF)


@register_jitable
def uint_shift_right(a, count):
    """A uint's `>>` is logical (NIR's ushr)."""
    return np.int64(a) >> (np.int64(count) & 31)


@register_jitable
def int_of_float(x):
    """int(x) of a float: truncated; NaN and values outside the int range give INT_MIN, as x86's cvttps2dq
    does (measured on llvmpipe, which converts with fptosi)."""
    x = np.float32(x)
    if x >= np.float32(-2147483648.0) and x < np.float32(2147483648.0):
        return np.int64(x)
    return np.int64(-2147483648)


@register_jitable
def uint_of_float(x):
    """uint(x) of a float: truncated; NaN and values outside 0 to 2**32 - 1 after truncation give 0xffffffff,
    as AVX-512's vcvttps2udq does (measured on llvmpipe on an AVX-512 host; GLSL leaves them undefined)."""
    x = np.float32(x)
    if x > np.float32(-1.0) and x < np.float32(4294967296.0):
        return np.int64(x)
    return np.int64(0xFFFFFFFF)


@register_jitable
def int_wrap(x):
    """An int +, -, * or unary - wrapped to 32 bits, as GLSL's int arithmetic is (measured on llvmpipe)."""
    return _int32(np.int64(x))


@register_jitable
def shift_left(a, count):
    """GLSL's `a << count`: llvmpipe uses the low 5 bits of the count (NIR's ishl), and the result wraps."""
    return _int32(np.int64(a) << (np.int64(count) & 31))


@register_jitable
def shift_right(a, count):
    """GLSL's `a >> count` on an int: arithmetic, by the low 5 bits of the count (NIR's ishr)."""
    return np.int64(a) >> (np.int64(count) & 31)


# --- the int versions of abs, sign, min, max and clamp (GLSL 3.30 section 8.3) ---

@register_jitable
def int_abs(x):
    return _int32(abs(np.int64(x)))            # abs(INT_MIN) wraps to INT_MIN


@register_jitable
def int_sign(x):
    x = np.int64(x)
    return np.int64(1) if x > 0 else (np.int64(-1) if x < 0 else np.int64(0))


@register_jitable
def int_min(x, y):
    x, y = np.int64(x), np.int64(y)
    return x if x < y else y


@register_jitable
def int_max(x, y):
    x, y = np.int64(x), np.int64(y)
    return x if x > y else y


@register_jitable
def int_clamp(x, low, high):
    return int_min(int_max(x, low), high)


# --- the built-ins that see a float's bits (GLSL 3.30 section 8.3), scalar ---

@intrinsic
def _float_bits(typingctx, x):
    def codegen(context, builder, signature, arguments):
        return builder.bitcast(arguments[0], ir.IntType(32))
    return types.int32(types.float32), codegen


@intrinsic
def _int_bits(typingctx, x):
    def codegen(context, builder, signature, arguments):
        return builder.bitcast(arguments[0], ir.FloatType())
    return types.float32(types.int32), codegen


def floatBitsToInt(value):
    """The bits of a float as an int."""
    return np.int64(np.float32(value).view(np.int32))


def intBitsToFloat(value):
    """The float whose bits are the int's (its low 32 bits)."""
    return np.int32(_int32(np.int64(value))).view(np.float32)


def isnan(value):
    value = np.float32(value)
    return bool(value != value)


def isinf(value):
    return bool(abs(np.float32(value)) == np.float32(np.inf))


@overload(floatBitsToInt)
def _floatBitsToInt(value):
    return lambda value: np.int64(_float_bits(np.float32(value)))


@overload(intBitsToFloat)
def _intBitsToFloat(value):
    return lambda value: _int_bits(np.int32(_int32(np.int64(value))))


@overload(isnan)
def _isnan(value):
    def impl(value):
        value = np.float32(value)
        return value != value
    return impl


@overload(isinf)
def _isinf(value):
    return lambda value: abs(np.float32(value)) == np.float32(np.inf)
