"""The dialect's operators and built-in functions (componentwise, scalar, geometric, matrices): hand values,
NumPy's order of operations, Python mode against compiled mode, and llvmpipe."""
import math

import numba
import numpy as np
import pytest

import pipeline.glsl as G
from pipeline.glsl import *   # noqa: F401,F403
from pipeline.shading.storage import load_vec4, store_vec4
from tests.unit.shading.helpers import H, W, bits, f32, run_on_llvmpipe, same


def test_hand_values():
    a, b = vec3(1, 2, 3), vec3(4, 5, 6)
    assert a + b == vec3(5, 7, 9) and a - b == vec3(-3, -3, -3) and a * b == vec3(4, 10, 18)
    assert 2 * a == vec3(2, 4, 6) and a / 2 == vec3(0.5, 1, 1.5) and 12 / b == vec3(3, 2.4, 2)
    assert -a == vec3(-1, -2, -3)
    assert dot(a, b) == 32 and type(dot(a, b)) is np.float32
    assert cross(vec3(1, 0, 0), vec3(0, 1, 0)) == vec3(0, 0, 1)
    assert length(vec2(3, 4)) == 5 and distance(vec2(0, 0), vec2(3, 4)) == 5
    assert normalize(vec3(0, 0, 5)) == vec3(0, 0, 1)
    m = mat2(1, 2, 3, 4)                 # columns (1,2), (3,4)
    assert m * vec2(1, 1) == vec2(4, 6)  # column combination
    assert vec2(1, 1) * m == vec2(3, 7)  # row vector
    assert m * m == mat2(7, 10, 15, 22)
    assert transpose(m) == mat2(1, 3, 2, 4) and determinant(m) == -2
    assert inverse(m) * m == mat2(1)
    assert clamp(vec3(-1, 0.5, 2), 0.0, 1.0) == vec3(0, 0.5, 1)
    assert mix(vec2(0, 10), vec2(10, 20), 0.5) == vec2(5, 15)
    assert step(0.5, vec2(0.2, 0.7)) == vec2(0, 1)
    assert smoothstep(0.0, 1.0, 0.5) == 0.5
    assert fract(f32(-1.25)) == 0.75 and mod(f32(5.5), f32(2)) == 1.5
    assert round(f32(2.5)) == 2 and round(3.5) == 4         # Mesa: roundEven
    assert abs(f32(-3)) == 3 and type(abs(f32(-3))) is np.float32 and max(1, 2.5) == 2.5
    assert abs(-3) == 3 and min(1, 2) == 1 and isinstance(abs(-3), np.integer)    # GLSL's int overloads
    assert sign(vec3(-2, 0, 3)) == vec3(-1, 0, 1)
    assert reflect(vec2(1, -1), vec2(0, 1)) == vec2(1, 1)
    assert faceforward(vec2(0, 1), vec2(0, -1), vec2(0, 1)) == vec2(0, 1)
    assert exp2(f32(10)) == 1024 and exp2(3) == 8 and pow(2.0, 0.0) == 1
    # nir_atan2: |y| == |x| gives atan(1.0), llvmpipe's polynomial value (0.78539485), not float32(pi / 4)
    assert atan(1.0, 1.0) == atan(f32(1.0)) == f32(0.78539485) and sqrt(4) == 2 and inversesqrt(4.0) == 0.5
    assert radians(180.0) == f32(math.pi)


def test_numpy_same_order():
    rng = np.random.default_rng(0)
    A = rng.standard_normal((200, 4)).astype(np.float32)
    B = rng.standard_normal((200, 4)).astype(np.float32)
    for a, b in zip(A, B):
        va, vb = vec4(*a), vec4(*b)
        p = a * b
        assert bits(dot(va, vb)) == bits(((p[3] + p[2]) + p[1]) + p[0])
        assert bits(length(va.xyz)) == bits(np.sqrt((a[2] * a[2] + a[1] * a[1]) + a[0] * a[0]))
        m = mat4(va, vb, va.wzyx, vb.yxwz)
        cols = [a, b, a[::-1], b[[1, 0, 3, 2]]]
        ref = ((cols[0] * b[0] + cols[1] * b[1]) + cols[2] * b[2]) + cols[3] * b[3]
        assert (bits(tuple(m * vb)) == bits(ref)).all()


@numba.njit
def _shader_a(p, q, s, m4, m3):
    n = normalize((m4 * vec4(p, 0.0)).xyz)
    c = clamp(q.xyz * 1.5, 0.0, 1.0)
    h = normalize(n + c)
    d = max(dot(n, h), 0.0)
    spec = pow(d, 16.0) + exp2(s) + exp(s * _C01) + log2(abs(s) + 1.0) + log(abs(s) + 2.0)
    # scalar float32 * Python-float literal rounds differently in the two modes (Numba
    # multiplies in float64), so scalar factors are float32 constants here
    t = sin(s) + cos(s) + tan(s * _C01) + atan(s) + atan(s, 2.0) + asin(s * _C001) + acos(s * _C001)
    w = mix(c, n, 0.25) + mix(c, n, c) + step(0.5, c) + smoothstep(0.0, 1.0, c) + fract(n * 3.0)
    w = w + mod(n, 0.3) + sign(n) + floor(n * 4.0) + ceil(n) + trunc(n * 2.0) + round(n * 3.0)
    w = w + reflect(n, h) + refract(n, h, 0.9) + faceforward(n, c, h) + cross(n, c) + sqrt(abs(n))
    w = w + inversesqrt(abs(n) + 1.0) + radians(n) + degrees(n) + min(n, c) + max(c, 0.2)
    r = m3 * w + w * m3 + vec3(length(w), distance(w, n), determinant(m3))
    mm = inverse(m3) * transpose(m3) + mat3(m4) * 2.0 - mat3(1.0) / 3.0
    v4 = vec4(r.x, r.yz, spec + t) + vec4(mm[1], q.w) + q.wzyx * m4 + -q + m4[2]
    return v4, mm, inverse(m4), vec2(d, fma(d, s, t)) + q.xy


def test_python_vs_compiled_random():
    rng = np.random.default_rng(2)
    for k in range(60):
        x = rng.uniform(-3, 3, 32).astype(np.float32)
        p = vec3(*x[:3]); q = vec4(*x[3:7]); s = x[7]
        m4 = mat4(*x[8:24]); m3 = mat3(*x[24:33]) if False else mat3(*x[16:25])
        py = _shader_a.py_func(p, q, s, m4, m3)
        jit = _shader_a(p, q, s, m4, m3)
        assert same(py, jit), (k, py, jit)


_C01 = f32(0.1)

_C001 = f32(0.01)


def test_scalar_builtins_python_vs_compiled():
    names = ["sin", "cos", "tan", "asin", "acos", "atan", "exp", "exp2", "log", "log2",
             "sqrt", "inversesqrt", "abs", "sign", "floor", "ceil", "trunc", "round", "fract",
             "radians", "degrees"]
    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.uniform(-5, 5, 50), rng.uniform(0.001, 1000, 50),
                         [0.0, -0.0, 1.0, 0.5, -0.5, 127.5, 128.5, -130.0]]).astype(np.float32)

    @numba.njit
    def run_all(xs, out):
        for i in range(xs.size):
            x = xs[i]
            out[0, i] = sin(x); out[1, i] = cos(x); out[2, i] = tan(x)
            out[3, i] = asin(x * _C01); out[4, i] = acos(x * _C01); out[5, i] = atan(x)
            out[6, i] = exp(x); out[7, i] = exp2(x); out[8, i] = log(x); out[9, i] = log2(x)
            out[10, i] = sqrt(x); out[11, i] = inversesqrt(x); out[12, i] = abs(x)
            out[13, i] = sign(x); out[14, i] = floor(x); out[15, i] = ceil(x)
            out[16, i] = trunc(x); out[17, i] = round(x); out[18, i] = fract(x)
            out[19, i] = radians(x); out[20, i] = degrees(x)
    out = np.zeros((len(names), xs.size), np.float32)
    with np.errstate(all="ignore"):
        run_all(xs, out)
    for k, name in enumerate(names):
        fn = getattr(G, name)
        for i, x in enumerate(xs):
            arg = x * _C01 if name in ("asin", "acos") else x
            with np.errstate(all="ignore"):
                py = fn(arg)
            assert same(py, out[k, i]), (name, x, py, out[k, i])
    jpow = numba.njit(lambda a, b: pow(a, b))
    for x in rng.uniform(0.01, 10, 100).astype(np.float32):
        for y in (f32(-2.5), f32(0.5), f32(3.0)):
            assert same(pow(x, y), jpow(x, y))


_CASES = [
    ("o = vec4(dot(i0, i1), dot(i0.xyz, i1.xyz), dot(i0.xy, i1.xy), length(i0));",
     lambda a, b, c, d, e: vec4(dot(a, b), dot(a.xyz, b.xyz), dot(a.xy, b.xy), length(a))),
    ("o = mat4(i0, i1, i2, i3) * i4;", lambda a, b, c, d, e: mat4(a, b, c, d) * e),
    ("o = i4 * mat4(i0, i1, i2, i3);", lambda a, b, c, d, e: e * mat4(a, b, c, d)),
    ("o = (mat4(i0, i1, i2, i3) * mat4(i4, i4.yxwz, i4.zwxy, i4.wzyx))[1];",
     lambda a, b, c, d, e: (mat4(a, b, c, d) * mat4(e, e.yxwz, e.zwxy, e.wzyx))[1]),
    ("o = vec4(mat3(i0.xyz, i1.xyz, i2.xyz) * i3.xyz, distance(i0.xyz, i3.xyz));",
     lambda a, b, c, d, e: vec4(mat3(a.xyz, b.xyz, c.xyz) * d.xyz, distance(a.xyz, d.xyz))),
    ("o = normalize(i0);", lambda a, b, c, d, e: normalize(a)),
    ("o = vec4(normalize(i0.xyz), inversesqrt(abs(i1.x)));",
     lambda a, b, c, d, e: vec4(normalize(a.xyz), inversesqrt(abs(b.x)))),
    ("o = mix(i0, i1, fract(i2));", lambda a, b, c, d, e: mix(a, b, fract(c))),
    ("o = clamp(i0, i1, i2) + smoothstep(i1, i2, i3);",
     lambda a, b, c, d, e: clamp(a, b, c) + smoothstep(b, c, d)),
    ("o = i0 * i1 + i2 - i3 / i1;", lambda a, b, c, d, e: a * b + c - d / b),
    ("o = reflect(i0, normalize(i1));", lambda a, b, c, d, e: reflect(a, normalize(b))),
    ("o = vec4(cross(i0.xyz, i2.xyz), determinant(mat4(i0,i1,i2,i3)));",
     lambda a, b, c, d, e: vec4(cross(a.xyz, c.xyz), determinant(mat4(a, b, c, d)))),
    ("o = vec4(determinant(mat3(i0.xyz, i1.xyz, i2.xyz)), determinant(mat2(i3)), "
     "refract(normalize(i0.xy), normalize(i1.xy), fract(i2.w)));",
     lambda a, b, c, d, e: vec4(determinant(mat3(a.xyz, b.xyz, c.xyz)), determinant(mat2(d.x, d.y, d.z, d.w)),
                             refract(normalize(a.xy), normalize(b.xy), fract(c.w)))),
    ("o = exp2(i0) + exp(i1) + mod(i2, i3) + floor(i3) + step(i0, i1);",
     lambda a, b, c, d, e: exp2(a) + exp(b) + mod(c, d) + floor(d) + step(a, b)),
]


@numba.njit
def _eval(fn, X, out):
    for r in range(X.shape[1]):
        o = fn(load_vec4(X[0, r], 0), load_vec4(X[1, r], 0), load_vec4(X[2, r], 0),
               load_vec4(X[3, r], 0), load_vec4(X[4, r], 0))
        store_vec4(out[r], 0, o)


@pytest.mark.gl
@pytest.mark.parametrize("k", range(len(_CASES)))
def test_against_llvmpipe(k):
    body, fn = _CASES[k]
    rng = np.random.default_rng(100 + k)
    X = rng.uniform(-8, 8, (5, W * H, 4)).astype(np.float32)
    ref = run_on_llvmpipe(body, list(X))
    out = np.zeros((W * H, 4), np.float32)
    _eval(numba.njit(fn), X, out)
    ok = (bits(ref) == bits(out)) | (np.isnan(ref) & np.isnan(out))
    assert ok.all(), f"{(~ok).sum()} of {ok.size} differ for {body}"
    for r in range(0, W * H, 997):       # Python mode agrees too
        py = fn(*[vec4(*X[j, r]) for j in range(5)])
        assert (bits(tuple(py)) == bits(out[r])).all()
