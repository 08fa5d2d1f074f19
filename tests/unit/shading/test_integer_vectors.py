"""uint, ivec2-4 and uvec2-4 (pipeline.shading.types and numba_types): GLSL's integer semantics as llvmpipe
computes them, worked out by hand, in Python (debug mode) and compiled alike."""
import numba
import numpy as np
import pytest

from pipeline.glsl import *   # noqa: F401,F403

INT_MIN, UINT_MAX = -2 ** 31, 2 ** 32 - 1


def operations(a, b, u, v):
    return (a + b, a - b, a * b, a // b, a % b, a << 31, a >> 1, ~a, -a, a & b, a | b, a ^ b,
            u + v, u - v, u * v, u // v, u % v, u << 31, u >> 1, ~u, -u, u >> ivec2(1, 33))


# a = (INT_MIN, -7), b = (-1, 3), u = (0xffffffff, 3), v = (0, 2). Worked out by hand: INT_MIN * -1 and INT_MIN / -1
# wrap to INT_MIN; -7 / 3 truncates to -2; % is the unsigned remainder of the bits (0x80000000 % 0xffffffff is
# 0x80000000, 0xfffffff9 % 3 is 0); a uint / 0 and % 0 give 0xffffffff; shifts use the count's low 5 bits (33: 1);
# an int >> is arithmetic, a uint's logical.
EXPECTED = (
    ivec2(2147483647, -4), ivec2(-2147483647, -10), ivec2(INT_MIN, -21), ivec2(INT_MIN, -2), ivec2(INT_MIN, 0),
    ivec2(0, INT_MIN), ivec2(-1073741824, -4), ivec2(2147483647, 6), ivec2(INT_MIN, 7),
    ivec2(INT_MIN, 1), ivec2(-1, -5), ivec2(2147483647, -6),
    uvec2(UINT_MAX, 5), uvec2(UINT_MAX, 1), uvec2(0, 6), uvec2(UINT_MAX, 1), uvec2(UINT_MAX, 1),
    uvec2(2 ** 31, 2 ** 31), uvec2(2 ** 31 - 1, 1), uvec2(0, UINT_MAX - 3), uvec2(1, UINT_MAX - 2),
    uvec2(2 ** 31 - 1, 1),
)


def _arguments():
    return ivec2(INT_MIN, -7), ivec2(-1, 3), uvec2(UINT_MAX, 3), uvec2(0, 2)


def test_integer_operators_in_python():
    assert operations(*_arguments()) == EXPECTED


def test_integer_operators_compiled_as_in_python():
    assert numba.njit(operations)(*_arguments()) == operations(*_arguments())


def conversions(x):
    return (ivec3(x), uvec3(x), ivec3(uvec3(ivec3(-1, 2, -3))), vec3(ivec3(-5, 16777217, 7)), bvec3(ivec3(0, -1, 2)),
            floatBitsToUint(x), floatBitsToInt(x), intBitsToFloat(ivec2(0x3F800000, -0x40800000)),
            uintBitsToFloat(uvec2(0x3F800000, 0xC0000000)), modf(x), uint(-1), uint(x.y))


def test_conversions_as_llvmpipe_converts():
    """int(x) and uint(x) truncate; out of range (and NaN) they give INT_MIN and 0xffffffff (measured on
    llvmpipe, an AVX-512 host); int <-> uint keep the bits."""
    x = vec3(1.9, -1.5, 3e9)
    (as_int, as_uint, round_trip, as_float, truths, uint_bits, int_bits, from_int, from_uint, (fraction, whole),
     minus_one, uint_of_negative) = conversions(x)
    assert as_int == ivec3(1, -1, INT_MIN) and as_uint == uvec3(1, UINT_MAX, 3000000000)
    assert round_trip == ivec3(-1, 2, -3) and as_float == vec3(-5.0, 16777216.0, 7.0)
    assert truths == bvec3(False, True, True)
    assert uint_bits == uvec3(0x3FF33333, 0xBFC00000, 0x4F32D05E) and int_bits == ivec3(0x3FF33333, -0x40400000, 0x4F32D05E)
    assert from_int == vec2(1.0, -1.0) and from_uint == vec2(1.0, -2.0)
    assert whole == vec3(1.0, -1.0, 3e9) and fraction == x - whole
    assert minus_one == UINT_MAX and uint_of_negative == UINT_MAX


def test_conversions_compiled_as_in_python():
    x = vec3(1.9, -1.5, 3e9)
    assert numba.njit(conversions)(x) == conversions(x)


def components(v, i):
    w = v.zyx
    return w.x, w[i], v.xy, uvec3(v).zx, lessThan(v, ivec3(0)), equal(v, v.xxx), abs(v), sign(v), min(v, 0), \
        max(v, ivec3(1, 2, 3)), clamp(uvec3(v), 2, 5)


def test_components_and_builtins():
    v = ivec3(-4, 0, 9)
    assert components(v, 1) == (9, 0, ivec2(-4, 0), uvec2(9, 2 ** 32 - 4), bvec3(True, False, False),
                                bvec3(True, False, False), ivec3(4, 0, 9), ivec3(-1, 0, 1), ivec3(-4, 0, 0),
                                ivec3(1, 2, 9), uvec3(5, 2, 5))
    assert numba.njit(components)(v, 1) == components(v, 1)


@pytest.mark.parametrize("mistake", [lambda: ivec2(1, 2) + uvec2(1, 2), lambda: ivec2(1, 2) / 2,
                                     lambda: ivec2(1, 2) + 0.5, lambda: ivec3(1, 2)])
def test_mistakes_raise_in_python(mistake):
    with pytest.raises(TypeError):
        mistake()
