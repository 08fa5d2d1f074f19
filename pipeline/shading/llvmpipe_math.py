"""llvmpipe's float32 arithmetic, ported so results match it bit for bit, in both modes: the
scalar primitives (floor, sqrt, division, bit casts: LLVM intrinsics when compiled), the fused
multiply-add the pipeline itself uses, denormals-are-zero, and gallivm's / NIR's polynomial
exp2, log2, pow, exp, log, sin, cos, tan, asin, acos and atan (Mesa 22.3; the measurements are in
notes/glsl-arithmetic.md)."""
import math

import numba
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.core.typing.templates import signature
from numba.extending import intrinsic, overload

from .componentwise import _dual, _gen_cw_impl, _py_map
from .numba_types import _FLT, _scalar_arg_check
from .types import _F32, _HALF, _ONE, _ZERO, _Vec, _f32, float32

# ---------------------------------------------------------------------------
# Scalar float32 primitives (both modes).  Each is a Python function working on
# numpy float32 plus a Numba intrinsic registered for the same object.
# ---------------------------------------------------------------------------
def _llvm_unary(name, llvm_name):
    @intrinsic
    def _intr(typingctx, x):
        _scalar_arg_check(name, x)

        def codegen(context, builder, sig, args):
            v = context.cast(builder, args[0], sig.args[0], types.float32)
            fn = builder.module.declare_intrinsic(llvm_name, [_FLT])
            return builder.call(fn, [v])
        return signature(types.float32, x), codegen
    return _intr


def _floor(x):
    return np.floor(_f32(x))


def _ceil(x):
    return np.ceil(_f32(x))


def _trunc(x):
    return np.trunc(_f32(x))


def _rint(x):
    return np.rint(_f32(x))


def _fabs(x):
    return np.abs(_f32(x))


def _sqrt(x):
    with np.errstate(all="ignore"):
        return np.sqrt(_f32(x))


def _fdiv(a, b):
    with np.errstate(all="ignore"):
        return _f32(a) / _f32(b)


def _register_unary(pf, ii):
    def ov(x):
        return lambda x: ii(x)
    overload(pf, inline="always")(ov)


for _pf, _ln in ((_floor, "llvm.floor"), (_ceil, "llvm.ceil"), (_trunc, "llvm.trunc"),
                 (_rint, "llvm.rint"), (_fabs, "llvm.fabs"), (_sqrt, "llvm.sqrt")):
    _register_unary(_pf, _llvm_unary(_pf.__name__, _ln))


@intrinsic
def _fdiv_intr(typingctx, a, b):
    _scalar_arg_check("/", a, b)

    def codegen(context, builder, sig, args):
        x = context.cast(builder, args[0], sig.args[0], types.float32)
        y = context.cast(builder, args[1], sig.args[1], types.float32)
        return builder.fdiv(x, y)
    return signature(types.float32, a, b), codegen


overload(_fdiv, inline="always")(lambda a, b: (lambda a, b: _fdiv_intr(a, b)))

# --- bit casts (for ported polynomial code) ---


def _bits(x):
    """float32 -> int32 bit pattern (as np.int32)."""
    return np.array(_f32(x), dtype=np.float32).view(np.int32)[()]


def _from_bits(i):
    return np.array(i, dtype=np.int64).astype(np.int32).view(np.float32)[()]


@intrinsic
def _bits_intr(typingctx, x):
    def codegen(context, builder, sig, args):
        v = context.cast(builder, args[0], sig.args[0], types.float32)
        return builder.bitcast(v, ir.IntType(32))
    return signature(types.int32, x), codegen


@intrinsic
def _from_bits_intr(typingctx, i):
    def codegen(context, builder, sig, args):
        v = context.cast(builder, args[0], sig.args[0], types.int32)
        return builder.bitcast(v, _FLT)
    return signature(types.float32, i), codegen


overload(_bits, inline="always")(lambda x: (lambda x: _bits_intr(x)))
overload(_from_bits, inline="always")(lambda i: (lambda i: _from_bits_intr(i)))

# --- fma: the true fused one (the pipeline's, and lp_build_mad's in the ports) ---
_SMALLEST_DENORMAL = _F32(1e-45)


def _flushing():
    """Whether this thread's float32 arithmetic flushes denormals: the stage loops set MXCSR's DAZ and FTZ
    (kernels/denormals.py), which numpy's float32 operations obey but Python's float64 ones here cannot see."""
    with np.errstate(all="ignore"):
        return _SMALLEST_DENORMAL * _ONE == _ZERO


def _fma_py(a, b, c):
    """Exactly rounded float32 fma: exact float64 product, TwoSum, midpoint fix; with denormals flushed, as
    the hardware's under DAZ and FTZ, when the thread flushes them."""
    if _flushing():
        return _daz(_fma_exact(_daz(_f32(a)), _daz(_f32(b)), _daz(_f32(c))))
    return _fma_exact(a, b, c)


def _fma_exact(a, b, c):
    a, b, c = float(_f32(a)), float(_f32(b)), float(_f32(c))
    p = a * b                        # exact: 24 x 24 bits
    s = p + c
    if not math.isfinite(s):
        with np.errstate(all="ignore"):
            return _F32(s)
    bp = s - c
    e = (p - bp) + (c - (s - bp))    # s + e == p + c exactly
    with np.errstate(all="ignore"):
        r = _F32(s)
        if e != 0.0 and float(r) != s:
            # s may sit exactly halfway between two float32s: then the exact
            # value lies on the side given by the sign of e.
            other = np.nextafter(r, _F32(np.inf) if s > float(r) else _F32(-np.inf))
            if float(other) - s == s - float(r):
                s2 = math.nextafter(s, math.inf if e > 0 else -math.inf)
                r = _F32(s2)
    return r


@intrinsic
def _fma_intr(typingctx, a, b, c):
    _scalar_arg_check("fma", a, b, c)

    def codegen(context, builder, sig, args):
        vs = [context.cast(builder, v, t, types.float32) for v, t in zip(args, sig.args)]
        fn = builder.module.declare_intrinsic("llvm.fma", [_FLT], ir.FunctionType(_FLT, [_FLT] * 3))
        return builder.call(fn, vs)
    return signature(types.float32, a, b, c), codegen


def _fmaf(a, b, c):
    """Scalar fused a*b + c for the ports below (lp_build_mad is llvm.fmuladd: fused on FMA CPUs)."""
    return _fma_py(a, b, c)


overload(_fmaf, inline="always")(lambda a, b, c: (lambda a, b, c: _fma_intr(a, b, c)))


def fused_multiply_add(a, b, c):
    """True fused multiply-add a*b + c with one float32 rounding (componentwise): the pipeline's
    interpolation step (llvmpipe's lp_build_fmuladd on an FMA CPU). Not GLSL's fma(), which
    llvmpipe rounds twice (pipeline.shading.scalar)."""
    if isinstance(a, _Vec) or isinstance(b, _Vec) or isinstance(c, _Vec):
        return _py_map(_fma_py, (a, b, c), "fused_multiply_add")
    return _fma_py(a, b, c)


def _fma_s(a, b, c):
    return _fma_intr(a, b, c)


_fma_jit = numba.njit(_fma_s)


@overload(fused_multiply_add)
def _ov_fma(a0, a1, a2):
    return _gen_cw_impl(_fma_jit, (a0, a1, a2), "fused_multiply_add")


# --- llvmpipe's own transcendentals (gallivm lp_bld_arit.c, Mesa 22.3), ported ---
# NIR path (lp_bld_nir.c; gallivm_nir_options set no lower_fpow / lower_fsin):
#   exp2 -> lp_build_exp2;  log2 -> lp_build_log2_safe (= lp_build_log2_approx with
#   handle_edge_cases);  pow -> lp_build_pow = exp2(log2_safe(x) * y), x == 0 -> 0;
#   exp(x) = exp2(x * log2 e) and log(x) = log2(x) * (1/log2 e) (glsl_to_nir, nir_fmul_imm);
#   sin / cos -> lp_build_sin_or_cos (cephes sin_ps/cos_ps with fused range reduction);
#   tan = sin / cos (GLSL builtin, true division).
# lp_build_polynomial evaluates even and odd coefficients separately with
# lp_build_mad (llvm.fmuladd, fused on FMA CPUs):  odd*x + even, each a Horner
# chain in x^2.  lp_build_cmp is an *unordered* compare (NaN compares true).
# llvmpipe's fragment threads run with DAZ/FTZ: a denormal input acts as a signed zero
# (exp2(-1e-40) = 1.0, log2(1e-40) = -inf, sin(1e-40) = 0), so inputs go through _daz.
_I_SIGN = np.int32(-2147483648)
_I_EXPM = np.int32(0x7f800000)


def _daz(x):
    """Denormals-are-zero: a denormal float32 becomes the zero of its sign."""
    i = _bits(x)
    if (i & _I_EXPM) == np.int32(0):
        return _from_bits(i & _I_SIGN)
    return x


_dual(_daz)

_EXP2_C = tuple(_F32(c) for c in (1.0, 0.693153073200168932794, 0.240153617044375388211,
                                  0.0558263180532956664775, 0.00898934009049466391101,
                                  0.00187757667519147912699))    # EXP_POLY_DEGREE 5
_LOG2_C = tuple(_F32(c) for c in (2.88539009343309178325, 0.961791550404184197881,
                                  0.577440339438736392009, 0.403343858251329912514,
                                  0.406718052498846252698))      # LOG_POLY_DEGREE 4 (22.3)
_E0, _E1, _E2, _E3, _E4, _E5 = _EXP2_C
_L0, _L1, _L2, _L3, _L4 = _LOG2_C
_EXP2_HI = _F32(128.0)
_EXP2_LO = _F32(-126.99999)
_LOG2E = _F32(1.4426950408889634)
_LN2 = _F32(1.0 / 1.4426950408889634)        # glsl_to_nir: flog2(x) * (1.0 / M_LOG2E)
_NAN = _F32(np.nan)
_INF = _F32(np.inf)


def _s_exp2_lp(x):
    x = _daz(x)
    if x > _EXP2_HI:                  # min/max that keep NaN
        x = _EXP2_HI
    if x < _EXP2_LO:
        x = _EXP2_LO
    fl = _floor(x)
    fpart = x - fl
    ipart = np.int32(fl)
    expipart = _from_bits((ipart + np.int32(127)) << np.int32(23))
    x2 = fpart * fpart
    even = _fmaf(x2, _fmaf(x2, _E4, _E2), _E0)
    odd = _fmaf(x2, _fmaf(x2, _E5, _E3), _E1)
    return expipart * _fmaf(odd, fpart, even)


def _s_log2_lp(x):
    """lp_build_log2_safe: log2 via (m-1)/(m+1) and a degree-4 polynomial in its square."""
    x = _daz(x)
    i = _bits(x)
    logexp = float32(((i & _I_EXPM) >> np.int32(23)) - np.int32(127))
    mant = _from_bits((i & np.int32(0x007fffff)) | np.int32(0x3f800000))
    y = _fdiv(mant - _ONE, mant + _ONE)
    z = y * y
    z2 = z * z
    even = _fmaf(z2, _fmaf(z2, _L4, _L2), _L0)
    odd = _fmaf(z2, _L3, _L1)
    pz = _fmaf(odd, z, even)
    res = _fmaf(y, pz, logexp)
    if not (x < _INF):                # unordered >= inf (NaN too; overridden below)
        res = _INF
    if not (x < _ZERO or x > _ZERO):  # unordered == 0
        res = -_INF
    if not (x >= _ZERO):              # unordered < 0: negative or NaN
        res = _NAN
    return res


def _s_pow_lp(x, y):
    """lp_build_pow: exp2(log2_safe(x) * y), 0 where x == 0 (unordered: NaN x gives 0 too)."""
    x = _daz(x)
    r = _s_exp2_lp(_s_log2_lp(x) * _daz(y))
    if not (x < _ZERO or x > _ZERO):
        r = _ZERO
    return r


def _s_exp_lp(x): return _s_exp2_lp(_daz(x) * _LOG2E)
def _s_log_lp(x): return _s_log2_lp(x) * _LN2


# lp_build_sin_or_cos constants (cephes), each rounded to float32 as lp_build_const_vec does
_FOPI = _F32(1.27323954473516)
_DP1 = _F32(-0.78515625)
_DP2 = _F32(-2.4187564849853515625e-4)
_DP3 = _F32(-3.77489497744594108e-8)
_CP0 = _F32(2.443315711809948E-005)
_CP1 = _F32(-1.388731625493765E-003)
_CP2 = _F32(4.166664568298827E-002)
_SP0 = _F32(-1.9515295891E-4)
_SP1 = _F32(8.3321608736E-3)
_SP2 = _F32(-1.6666654611E-1)
_TWO31 = _F32(2147483648.0)


def _sincos_lp(a, is_cos):
    """lp_build_sin_or_cos, step by step (integer ops only on the low bits that matter, so
    int32 wrap-around and Numba's int64 promotion agree)."""
    a = _daz(a)
    ia = _bits(a)
    x_abs = _from_bits(ia & np.int32(0x7fffffff))
    scale_y = x_abs * _FOPI
    if scale_y < _TWO31:              # cvttps2dq: out of range / NaN -> 0x80000000
        emm2_i = np.int32(scale_y)
    else:
        emm2_i = _I_SIGN
    emm2_add = emm2_i + np.int32(1)
    emm2_and = emm2_add & np.int32(-2)
    y_2 = float32(emm2_and)
    if is_cos:
        emm2_2 = ((emm2_and & np.int32(7)) - np.int32(2)) & np.int32(7)
        neg = (emm2_2 & np.int32(4)) == np.int32(0)
    else:
        emm2_2 = emm2_and & np.int32(7)
        neg = (ia < np.int32(0)) != ((emm2_add & np.int32(4)) != np.int32(0))
    use_sin_poly = (emm2_2 & np.int32(2)) == np.int32(0)
    x_1 = _fmaf(y_2, _DP1, x_abs)
    x_2 = _fmaf(y_2, _DP2, x_1)
    x_3 = _fmaf(y_2, _DP3, x_2)
    z = x_3 * x_3
    y_6 = _fmaf(_fmaf(z, _CP0, _CP1), z, _CP2)
    y_8 = (y_6 * z) * z
    y_10 = (y_8 - z * _HALF) + _ONE
    y2_6 = _fmaf(_fmaf(z, _SP0, _SP1), z, _SP2)
    y2_9 = _fmaf(y2_6 * z, x_3, x_3)
    r = y2_9 if use_sin_poly else y_10
    if neg:
        r = -r
    r = r if r < _ONE else _ONE       # minps(r, 1): NaN -> 1
    r = r if r > -_ONE else -_ONE     # maxps(r, -1)
    if (ia & _I_EXPM) == _I_EXPM:     # inf / NaN input -> NaN
        r = _NAN
    return r


def _s_sin_lp(x): return _sincos_lp(x, False)
def _s_cos_lp(x): return _sincos_lp(x, True)
def _s_tan_lp(x): return _fdiv(_s_sin_lp(x), _s_cos_lp(x))   # GLSL builtin: sin / cos


for _f in (_s_exp2_lp, _s_log2_lp, _s_pow_lp, _s_exp_lp, _s_log_lp, _sincos_lp,
           _s_sin_lp, _s_cos_lp, _s_tan_lp):
    _dual(_f)


# --- asin / acos / atan: NIR-level polynomials (GLSL builtin_functions.cpp asin_expr;
# nir_builtin_builder.c nir_atan), evaluated by llvmpipe without fusion (lower_ffma32).
# fsign is lp_build_sgn: +-1 from the sign bit, 0 where x == 0 (unordered: NaN -> 0).
def _lp_sgn(x):
    if not (x < _ZERO or x > _ZERO):
        return _ZERO
    return -_ONE if _bits(x) < np.int32(0) else _ONE


_PI_2F = _F32(math.pi / 2)                      # M_PI_2f
_PI_4M1 = _F32(_F32(math.pi / 4) - _ONE)        # M_PI_4f - 1.0f (float arithmetic)
_ASIN_P = (_F32(0.086566724), _F32(-0.03102955))
_ACOS_P = (_F32(0.08132463), _F32(-0.02363318))
_AT1, _AT3, _AT5, _AT7, _AT9, _AT11 = (_F32(0.9999793128310355), _F32(-0.3326756418091246),
                                       _F32(0.1938924977115610), _F32(-0.1173503194786851),
                                       _F32(0.0536813784310406), _F32(-0.0121323213173444))
_MTWO = _F32(-2.0)


def _asin_expr(x, p0, p1):
    """sign(x) * (pi/2 - sqrt(1 - |x|) * (pi/2 + |x|*((pi/4 - 1) + |x|*(p0 + |x|*p1))))"""
    x = _daz(x)
    ax = _fabs(x)
    inner = _PI_2F + ax * (_PI_4M1 + ax * (p0 + ax * p1))
    return _lp_sgn(x) * (_PI_2F - _sqrt(_ONE - ax) * inner)


def _s_asin_nir(x): return _asin_expr(x, _ASIN_P[0], _ASIN_P[1])
def _s_acos_nir(x): return _PI_2F - _asin_expr(x, _ACOS_P[0], _ACOS_P[1])


def _s_atan_nir(x):
    """nir_atan after nir_opt_algebraic: the x^11 term becomes (x^9 * c11) * x^2 (the
    'fmul(fmul(a, b) used once, #c) -> fmul(fmul(a, c), b)' rule); no NaN fix-up in GL."""
    x = _daz(x)
    ax = _fabs(x)
    mn = ax if ax < _ONE else _ONE    # minps(|x|, 1)
    mx = ax if ax > _ONE else _ONE    # maxps(|x|, 1)
    t = _fdiv(mn, mx)
    t2 = t * t
    t3 = t2 * t
    t5 = t3 * t2
    t7 = t5 * t2
    t9 = t7 * t2
    t1 = _daz(t * _AT1)                # FTZ: only this term can be a lone denormal
    s = ((((t1 + t3 * _AT3) + t5 * _AT5) + t7 * _AT7) + t9 * _AT9) + (t9 * _AT11) * t2
    if not (_ONE >= ax):              # flt(1, |x|), unordered
        s = (s * _MTWO + _PI_2F) + s
    return s * _lp_sgn(x)


_HUGE = _F32(1e18)
_QUARTER = _F32(0.25)


def _s_atan2_nir(y, x):
    """nir_atan2 (nir_builtin_builder.c): rotate the left half-plane by pi/2, scale a huge denominator by
    1/4, tan = |s * scale * (1 / (t * scale))| (1 where |x| == |y|), atan of it plus pi/2 if rotated, the
    sign from fmin(y, 1 / (t * scale)) < 0. NIR's compares are ordered, fmin is llvmpipe's."""
    y, x = _daz(y), _daz(x)
    flip = _ZERO >= x
    ax = _fabs(x)
    s = ax if flip else y
    t = y if flip else ax
    scale = _QUARTER if _fabs(t) >= _HUGE else _ONE
    rcp_scaled_t = _fdiv(_ONE, t * scale)
    tangent = _ONE if ax == _fabs(y) else _fabs((s * scale) * rcp_scaled_t)
    arc = (_PI_2F if flip else _ZERO) + _s_atan_nir(tangent)
    smaller = rcp_scaled_t if y != y else (y if rcp_scaled_t != rcp_scaled_t else
                                         (y if y < rcp_scaled_t else rcp_scaled_t))
    return -arc if smaller < _ZERO else arc


for _f in (_lp_sgn, _asin_expr, _s_asin_nir, _s_acos_nir, _s_atan_nir, _s_atan2_nir):
    _dual(_f)
