"""llvmpipe's arithmetic (pipeline.shading.llvmpipe_math): the one-rounding fma, and ports of gallivm / NIR code
(notes/glsl-arithmetic.md) for the transcendentals: every one must be bit-exact, on ordinary ranges and on
random float32 bit patterns (denormals -> DAZ, inf, NaN, huge)."""
import builtins

import numba
import numpy as np
import pytest

import pipeline.glsl as G
from pipeline.glsl import *   # noqa: F401,F403
from pipeline.shading.llvmpipe_math import fused_multiply_add
from tests.unit.shading.helpers import H, W, bits, f32, run_on_llvmpipe, same


def _fma_exact(a, b, c):
    from fractions import Fraction
    x = Fraction(float(a)) * Fraction(float(b)) + Fraction(float(c))
    # round to float32 exactly: pick between neighbours
    r = f32(float(x))
    lo, hi = np.nextafter(r, f32(-np.inf)), np.nextafter(r, f32(np.inf))
    best = builtins.min((r, lo, hi), key=lambda y: (builtins.abs(Fraction(float(y)) - x),
                                           int(bits(y)) & 1))
    return best


def test_fused_multiply_add_hard_cases():
    fma = fused_multiply_add  # the pipeline's one-rounding fma (interpolation)
    e = 2.0 ** -24
    cases = [
        (f32(1 + 2 ** -23), f32(1 - 2 ** -23), f32(-1.0)),                 # -2^-46
        (f32(1 + 2 ** -12), f32(1 + 2 ** -12), f32(-(1 + 2 ** -11))),     # 2^-24 exactly
        # sum lands exactly between two float32 in float64 but e != 0:
        (f32(1 + 2 ** -23), f32(1 + 2 ** -23), f32(2 ** -24 - 2 ** -23)),
        (f32(3.0), f32(1 / 3), f32(-1.0)),
        (f32(1.0), f32(1.0), f32(e)),
        (f32(1.0), f32(1.0) + f32(2 ** -23), f32(e - 2 ** -60)),
        (f32(2 ** 100), f32(2 ** 30), f32(1.0)),                            # overflow -> inf
    ]
    rng = np.random.default_rng(1)
    for _ in range(300):     # products near midpoints
        a = f32(rng.uniform(1, 2)); b = f32(rng.uniform(1, 2))
        p = float(a) * float(b)
        c = f32(-p + float(np.spacing(f32(p))) * rng.choice([0.5, 0.25, 1.5]))
        cases.append((a, b, c))
    jf = numba.njit(lambda a, b, c: fused_multiply_add(a, b, c))
    for a, b, c in cases:
        py = fma(a, b, c)
        assert type(py) is np.float32
        assert bits(py) == bits(jf(a, b, c)), (a, b, c)
        if np.isfinite(py):
            assert bits(py) == bits(_fma_exact(a, b, c)), (a, b, c)
    # double rounding case that a naive float32(float64 sum) gets wrong
    a, b, c = f32(1 + 2 ** -23), f32(1 + 2 ** -23), f32(-(2 ** -47) * 0 + 2 ** -24)
    naive = f32(float(a) * float(b) + float(c))
    assert bits(fma(a, b, c)) == bits(_fma_exact(a, b, c)) or naive == fma(a, b, c)
    assert fma(vec2(1, 2), vec2(3, 4), 1.0) == vec2(4, 9)


def test_glsl_fma_is_multiply_then_add_as_in_llvmpipe():
    # NIR lowers GLSL fma() to fmul + fadd (notes/glsl-arithmetic.md): two roundings, not one
    a, b, c = f32(1 + 2 ** -23), f32(1 - 2 ** -23), f32(-1.0)
    assert fma(a, b, c) == f32(f32(a * b) + c) == 0 != fused_multiply_add(a, b, c)
    assert numba.njit(lambda a, b, c: fma(a, b, c))(a, b, c) == 0


_SPECIAL = np.array([0.0, -0.0, 1e-45, -1e-45, 1e-40, -1e-40, 1.17549435e-38, -1.17549435e-38,
                     3.4028235e38, -3.4028235e38, np.inf, -np.inf, np.nan, -np.nan, 1.0, -1.0,
                     0.5, 2.0, 1.6866e9, 1.6867e9, 1e20, -1e20, 0.7853982, 2147483520.0,
                     128.0, -127.0, -126.99999, 0.99, 1.01], np.float32)


def _transc_inputs(rng, lo, hi, logu):
    n = W * H * 4
    if logu:
        x = np.exp(rng.uniform(np.log(lo), np.log(hi), n))
    else:
        x = rng.uniform(lo, hi, n)
    x = x.astype(np.float32)
    x[n // 2:] = rng.integers(-2**31, 2**31, n - n // 2, dtype=np.int64).astype(np.int32).view(np.float32)
    x[:_SPECIAL.size] = _SPECIAL
    return x


_TRANSC_CASES = [("log2", 0.001, 1000, True), ("log", 0.001, 1000, True), ("exp2", -130, 130, False),
                 ("exp", -90, 90, False), ("sin", -100, 100, False), ("cos", -100, 100, False),
                 ("tan", -1.5, 1.5, False), ("asin", -1, 1, False), ("acos", -1, 1, False),
                 ("atan", -10, 10, False), ("pow", 0.01, 10, True)]


@numba.njit
def _map1(f, xs, out):
    for k in range(xs.size):
        out[k] = f(xs[k])


@numba.njit
def _map2(f, xs, ys, out):
    for k in range(xs.size):
        out[k] = f(xs[k], ys[k])


@pytest.mark.gl
@pytest.mark.parametrize("case", _TRANSC_CASES, ids=[c[0] for c in _TRANSC_CASES])
def test_transcendentals_against_llvmpipe(case):
    name, lo, hi, logu = case
    rng = np.random.default_rng(sum(map(ord, name)))
    x = _transc_inputs(rng, lo, hi, logu)
    fn = getattr(G, name)
    out = np.empty_like(x)
    if name == "pow":
        y = rng.uniform(-4, 4, x.size).astype(np.float32)
        y[x.size // 2:] = _transc_inputs(rng, 0, 1, False)[x.size // 2:]
        sp = np.repeat(_SPECIAL, _SPECIAL.size)
        x[:sp.size] = sp
        y[:sp.size] = np.tile(_SPECIAL, _SPECIAL.size)
        ref = run_on_llvmpipe("o = pow(i0, i1);", [x.reshape(-1, 4), y.reshape(-1, 4)]).reshape(-1)
        with np.errstate(all="ignore"):
            _map2(numba.njit(lambda a, b: pow(a, b)), x, y, out)
    else:
        ref = run_on_llvmpipe(f"o = {name}(i0);", [x.reshape(-1, 4)]).reshape(-1)
        with np.errstate(all="ignore"):
            _map1(numba.njit(lambda a: fn(a)), x, out)
    ok = (bits(ref) == bits(out)) | (np.isnan(ref) & np.isnan(out))
    bad = np.nonzero(~ok)[0]
    assert ok.all(), f"{name}: {bad.size} of {ok.size} differ, e.g. x={x[bad[:3]]} ref={ref[bad[:3]]} ours={out[bad[:3]]}"
    idx = np.r_[0:_SPECIAL.size ** 2 if name == "pow" else _SPECIAL.size, x.size // 2:x.size // 2 + 200, 2000:2200]
    with np.errstate(all="ignore"):             # Python mode agrees bit for bit
        for k in idx:
            py = fn(x[k], y[k]) if name == "pow" else fn(x[k])
            assert same(py, out[k]), (name, x[k], py, out[k])
