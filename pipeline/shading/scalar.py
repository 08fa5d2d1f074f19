"""The scalar built-ins (componentwise on vectors): angle conversion, rounding, min/max/clamp,
mix/step/smoothstep, sqrt, and the transcendentals. Each is a plain-Python float32 function that is
also its own Numba implementation (pipeline.shading.componentwise); the transcendentals are the
llvmpipe ports of pipeline.shading.llvmpipe_math."""
from numba.core import types
from numba.extending import overload, register_jitable

from .componentwise import _componentwise, _dual
from .integer import int_abs, int_clamp, int_max, int_min, int_sign
from .llvmpipe_math import (_ceil, _fabs, _fdiv, _floor, _rint, _s_acos_nir, _s_asin_nir, _s_atan_nir, _s_atan2_nir,
                            _s_cos_lp, _s_exp2_lp, _s_exp_lp, _s_log2_lp, _s_log_lp, _s_pow_lp, _s_sin_lp,
                            _s_tan_lp, _sqrt, _trunc)
from .types import _F32, _HALF as _HALF_F, _ONE, _THREE, _TWO, _ZERO


@register_jitable
def fma(a, b, c):
    """GLSL fma() as llvmpipe computes it: NIR lowers it to a multiply and an add, each rounded
    (notes/glsl-arithmetic.md), so shaders match the reference."""
    return a * b + c


# ---------------------------------------------------------------------------
# Scalar implementations (plain Python on float32; njit-compiled unchanged)
# ---------------------------------------------------------------------------
_DEG2RAD = _F32(0.017453292519943295)
_RAD2DEG = _F32(57.29577951308232)


def _s_radians(x): return x * _DEG2RAD
def _s_degrees(x): return x * _RAD2DEG
def _s_sqrt(x): return _sqrt(x)
def _s_inversesqrt(x): return _fdiv(_ONE, _sqrt(x))
def _s_abs(x): return _fabs(x)


_SMALLEST_NORMAL = _F32(1.1754944e-38)


def _s_sign(x):
    # lp_build_sgn under denormals-are-zero (measured): NaN, -0.0 and denormals give +0.0
    if x >= _SMALLEST_NORMAL:
        return _ONE
    if x <= -_SMALLEST_NORMAL:
        return -_ONE
    return _ZERO


def _s_floor(x): return _floor(x)
def _s_ceil(x): return _ceil(x)
def _s_trunc(x): return _trunc(x)
def _s_round(x): return _rint(x)        # Mesa: round() is roundEven
def _s_fract(x): return x - _floor(x)
def _s_mod(x, y): return x - y * _floor(_fdiv(x, y))
# llvmpipe's min and max (measured, notes/llvmpipe-corrections.md): a NaN operand gives the other one, and a
# tie (-0.0 and +0.0) the second, as x86 minps / maxps do
def _s_min(x, y):
    if x != x:
        return y
    if y != y:
        return x
    return x if x < y else y


def _s_max(x, y):
    if x != x:
        return y
    if y != y:
        return x
    return x if x > y else y


def _s_clamp(x, lo, hi):
    return _s_min(_s_max(x, lo), hi)


def _s_mix(x, y, a): return x + a * (y - x)        # llvmpipe's lerp (measured)
def _s_step(edge, x): return _ONE if x >= edge else _ZERO      # an ordered compare: 0 for a NaN


def _s_smoothstep(e0, e1, x):
    t = _s_clamp(_fdiv(x - e0, e1 - e0), _ZERO, _ONE)
    return t * (t * (_THREE - _TWO * t))          # Mesa builtin order (measured)


# The hyperbolic functions as Mesa's GLSL compiler writes them (builtin_functions.cpp _sinh ... _atanh), from the
# ports above
_TEN = _F32(10.0)
_MINUS_TEN = _F32(-10.0)


def _s_sinh(x): return _HALF_F * (_s_exp_lp(x) - _s_exp_lp(-x))
def _s_cosh(x): return _HALF_F * (_s_exp_lp(x) + _s_exp_lp(-x))


def _s_tanh(x):
    t = _s_min(_s_max(x, _MINUS_TEN), _TEN)      # [-10, 10]: beyond, e^-t vanishes next to e^t
    return _fdiv(_s_exp_lp(t) - _s_exp_lp(-t), _s_exp_lp(t) + _s_exp_lp(-t))


def _s_asinh(x): return _s_sign(x) * _s_log_lp(_fabs(x) + _sqrt(x * x + _ONE))
def _s_acosh(x): return _s_log_lp(x + _sqrt(x * x - _ONE))
def _s_atanh(x): return _HALF_F * _s_log_lp(_fdiv(_ONE + x, _ONE - x))


radians = _componentwise("radians", _s_radians, 1)
degrees = _componentwise("degrees", _s_degrees, 1)
# Defaults = best measured match to llvmpipe (notes/glsl-arithmetic.md):
sin = _componentwise("sin", _s_sin_lp, 1)        # ported lp_build_sin: bit-exact
cos = _componentwise("cos", _s_cos_lp, 1)        # ported lp_build_cos: bit-exact
tan = _componentwise("tan", _s_tan_lp, 1)        # sin / cos of the ports
asin = _componentwise("asin", _s_asin_nir, 1)    # GLSL asin_expr polynomial: bit-exact
acos = _componentwise("acos", _s_acos_nir, 1)    # pi/2 - asin_expr: bit-exact
_atan1 = _componentwise("atan", _s_atan_nir, 1)  # nir_atan (after opt_algebraic): bit-exact
_atan2 = _componentwise("atan", _s_atan2_nir, 2)  # nir_atan2: bit-exact
pow = _componentwise("pow", _s_pow_lp, 2)        # ported lp_build_pow: bit-exact
exp = _componentwise("exp", _s_exp_lp, 1)        # ported lp_build_exp2: bit-exact
log = _componentwise("log", _s_log_lp, 1)        # ported lp_build_log2_safe * ln2: bit-exact
exp2 = _componentwise("exp2", _s_exp2_lp, 1)     # ported lp_build_exp2: bit-exact
log2 = _componentwise("log2", _s_log2_lp, 1)     # ported lp_build_log2_safe: bit-exact
sqrt = _componentwise("sqrt", _s_sqrt, 1)
inversesqrt = _componentwise("inversesqrt", _s_inversesqrt, 1)
sinh = _componentwise("sinh", _s_sinh, 1)
cosh = _componentwise("cosh", _s_cosh, 1)
tanh = _componentwise("tanh", _s_tanh, 1)
asinh = _componentwise("asinh", _s_asinh, 1)
acosh = _componentwise("acosh", _s_acosh, 1)
atanh = _componentwise("atanh", _s_atanh, 1)
abs = _componentwise("abs", _s_abs, 1, integer=int_abs)
sign = _componentwise("sign", _s_sign, 1, integer=int_sign)
floor = _componentwise("floor", _s_floor, 1)
ceil = _componentwise("ceil", _s_ceil, 1)
trunc = _componentwise("trunc", _s_trunc, 1)
round = _componentwise("round", _s_round, 1)
roundEven = _componentwise("roundEven", _s_round, 1)
fract = _componentwise("fract", _s_fract, 1)
mod = _componentwise("mod", _s_mod, 2)
min = _componentwise("min", _s_min, 2, integer=int_min)
max = _componentwise("max", _s_max, 2, integer=int_max)
clamp = _componentwise("clamp", _s_clamp, 3, integer=int_clamp)
mix = _componentwise("mix", _s_mix, 3)
step = _componentwise("step", _s_step, 2)
smoothstep = _componentwise("smoothstep", _s_smoothstep, 3)


def atan(y, x=None):
    """GLSL atan(y_over_x) or atan(y, x)."""
    if x is None:
        return _atan1(y)
    return _atan2(y, x)


@overload(atan)
def _ov_atan(y, x=None):
    if x is None or isinstance(x, types.NoneType) or isinstance(x, types.Omitted):
        def impl(y, x=None):
            return _atan1(y)
    else:
        def impl(y, x=None):
            return _atan2(y, x)
    return impl


def modf(x):
    """GLSL modf(x, out i) as `fraction, whole = modf(x)`: whole = trunc(x), fraction = x - whole (Mesa's
    builtin_functions.cpp _modf)."""
    whole = trunc(x)
    return x - whole, whole


_dual(modf)
