"""GLSL's integer `/` and `%` as llvmpipe computes them, written in Python `//` and `%` (which Python defines
otherwise): the compiler (compiler/transform.py) rewrites an int `a // b` into int_divide(a, b) and an int
`a % b` into int_remainder(a, b), in both modes.

Measured on llvmpipe (Mesa 22.3.6, notes/llvmpipe-corrections.md): `/` truncates toward zero and gives 0
for a divisor of 0 (lp_bld_nir.c do_int_divide); `%` is an unsigned remainder of the two 32-bit patterns
(Mesa lowers GLSL's `%`, undefined for negative operands, to nir_op_umod), so -7 % 3 is 0, and x % 0 is -1."""
import numpy as np
from numba.extending import register_jitable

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
