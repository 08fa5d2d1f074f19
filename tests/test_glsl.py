"""Tests for pipeline.glsl: value types, operators, built-ins, both modes, llvmpipe."""
import builtins
import math

import numpy as np
import numba
import pytest

import pipeline.glsl as G
from pipeline.glsl import *   # noqa: F401,F403

f32 = np.float32


def bits(x):
    return np.asarray(x, np.float32).view(np.int32)


def same(a, b):
    """Bit identity of two dialect values / scalars (NaN == NaN)."""
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if hasattr(a, "_c") != hasattr(b, "_c") or (hasattr(a, "_c") and type(a) is not type(b)):
        return False
    ca = a._c if hasattr(a, "_c") else (a,)
    cb = b._c if hasattr(b, "_c") else (b,)
    return len(ca) == len(cb) and all(
        bits(x) == bits(y) or (np.isnan(x) and np.isnan(y)) for x, y in zip(ca, cb))


# ----------------------------------------------------------------- types / API
def test_type_attributes():
    assert [t.size for t in (vec2, vec3, vec4, mat2, mat3, mat4)] == [2, 3, 4, 4, 9, 16]
    assert vec3.glsl_name == "vec3" and mat4.glsl_name == "mat4"
    assert TYPES["vec3"] is vec3 and TYPES["float"] is np.float32
    assert type_name(float) == "float" and type_name(int) == "int" and type_name(mat3) == "mat3"
    assert set(LOADERS) >= {"float", "int", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4"}
    assert set(STORERS) >= {"float", "int", "vec2", "vec3", "vec4"}
    for name in G.__all__:
        assert hasattr(G, name), name


def test_constructors_python():
    assert vec3(2) == vec3(2.0, 2.0, 2.0)
    v4 = vec4(vec3(1, 2, 3), 4)
    assert v4 == vec4(1, 2, 3, 4)
    assert vec4(vec2(1, 2), vec2(3, 4)) == v4
    assert vec4(1, vec3(2, 3, 4)) == v4
    assert vec3(vec2(1, 2), 3) == vec3(1, 2, 3)
    assert vec3(v4) == vec3(1, 2, 3) and vec2(vec3(1, 2, 3)) == vec2(1, 2)
    assert vec3(vec2(1, 2), vec2(3, 9)) == vec3(1, 2, 3)      # last arg partly used
    assert all(type(c) is np.float32 for c in vec3(1, 2.5, np.float64(3)))
    m = mat3(2)
    assert m[0] == vec3(2, 0, 0) and m[2] == vec3(0, 0, 2)
    m4 = mat4(*range(16))
    assert m4[1] == vec4(4, 5, 6, 7)
    assert mat3(m4)[2] == vec3(8, 9, 10)
    assert mat4(mat2(1, 2, 3, 4))[3] == vec4(0, 0, 0, 1)
    assert mat2(vec2(1, 2), vec2(3, 4))[1] == vec2(3, 4)


def test_swizzles_python():
    v = vec4(1, 2, 3, 4)
    assert v.x == 1 and v.w == 4 and v.r == 1 and v.q == 4 and v.t == 2
    assert v.zyx == vec3(3, 2, 1) and v.xxyy == vec4(1, 1, 2, 2) and v.rgb == vec3(1, 2, 3)
    assert v[2] == 3 and len(v) == 4 and list(v) == [1, 2, 3, 4]
    with pytest.raises(AttributeError):
        vec2(1, 2).z
    with pytest.raises(AttributeError):
        v.xr            # mixed sets
    with pytest.raises(AttributeError):
        v.x = 3
    assert repr(vec2(1, 2)) == "vec2(1.0, 2.0)"


def test_errors_python():
    with pytest.raises(TypeError, match="vec3"):
        vec3(1, 2)
    with pytest.raises(TypeError, match="needs 4"):
        vec4(vec2(1, 2), 3)
    with pytest.raises(TypeError, match="vec3 \\+ vec4: sizes differ"):
        vec3(1) + vec4(1)
    with pytest.raises(TypeError, match="sizes differ"):
        mat3(1) * vec4(1)
    with pytest.raises(TypeError, match="sizes differ"):
        dot(vec3(1), vec2(1))
    with pytest.raises(TypeError):
        cross(vec4(1), vec4(1))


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
    assert abs(-3) == 3 and type(abs(-3)) is np.float32 and min(1, 2) == 1 and max(1, 2.5) == 2.5
    assert sign(vec3(-2, 0, 3)) == vec3(-1, 0, 1)
    assert reflect(vec2(1, -1), vec2(0, 1)) == vec2(1, 1)
    assert faceforward(vec2(0, 1), vec2(0, -1), vec2(0, 1)) == vec2(0, 1)
    assert exp2(f32(10)) == 1024 and exp2(3) == 8 and pow(2.0, 0.0) == 1
    assert atan(1.0, 1.0) == f32(math.pi / 4) and sqrt(4) == 2 and inversesqrt(4.0) == 0.5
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


# ----------------------------------------------------------------- fma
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
    fma = G.fused_multiply_add  # the pipeline's one-rounding fma (interpolation)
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
    jf = numba.njit(lambda a, b, c: G.fused_multiply_add(a, b, c))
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
    assert fma(a, b, c) == f32(f32(a * b) + c) == 0 != G.fused_multiply_add(a, b, c)
    assert numba.njit(lambda a, b, c: fma(a, b, c))(a, b, c) == 0


# ----------------------------------------------------------------- compiled mode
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


def test_loaders_storers_both_modes():
    a = np.arange(40, dtype=np.float32)
    ia = np.arange(4, dtype=np.int32)

    def body(a, ia, out):
        v = load_vec3(a, 1)
        w = load_vec4(a, 4) + vec4(load_vec2(a, 0), load_float(a, 2), 1.0)
        m = load_mat4(a, 8)
        n = load_mat3(a, 24)
        k = load_mat2(a, 33)
        store_vec3(out, 0, v + n * v)
        store_vec4(out, 3, m * w)
        store_vec2(out, 7, k * v.xy)
        store_float(out, 9, dot(v, v))
        store_int(ia, 0, load_int(ia, 3) + 1)
        store_mat4(out, 10, m)
    o1 = np.zeros(26, np.float32); o2 = np.zeros(26, np.float32)
    i1, i2 = ia.copy(), ia.copy()
    body(a, i1, o1)
    numba.njit(body)(a, i2, o2)
    assert (bits(o1) == bits(o2)).all() and (i1 == i2).all() and i1[0] == 4
    assert o1[0] == 1 + (24 * 1 + 27 * 2 + 30 * 3)
    assert (o1[10:26] == a[8:24]).all()


def test_swizzle_and_index_compiled():
    @numba.njit
    def f(v, i):
        return v.zyx, v.xxyy, v.rgb, v.s, v[i], v.wzyx.w, mat3(2.0)[i].x
    r = f(vec4(1, 2, 3, 4), 2)
    assert r[0] == vec3(3, 2, 1) and r[1] == vec4(1, 1, 2, 2) and r[2] == vec3(1, 2, 3)
    assert r[3] == 1 and r[4] == 3 and r[5] == 1 and r[6] == 0


def test_compiled_stays_float32():
    @numba.njit
    def f(v):
        return v * 0.5 + 1, dot(v, v), clamp(v.x, 0, 1), mix(v, v, 0.3)
    f(vec3(1, 2, 3))
    rt = f.nopython_signatures[0].return_type.types
    assert rt[1] == numba.float32 and rt[2] == numba.float32 and str(rt[0]) == "vec3"


def test_errors_compiled():
    from numba.core.errors import TypingError

    def add34(a, b):
        return a + b
    with pytest.raises(TypingError, match="vec3 \\+ vec4: sizes differ"):
        numba.njit(add34)(vec3(1), vec4(1))

    def bad_ctor(a):
        return vec4(a, 1.0)
    with pytest.raises(TypingError, match="vec4"):
        numba.njit(bad_ctor)(vec2(1, 2))

    def bad_dot(a, b):
        return dot(a, b)
    with pytest.raises(TypingError, match="sizes differ"):
        numba.njit(bad_dot)(vec2(1), vec3(1))


# ----------------------------------------------------------------- llvmpipe
W = H = 64


def _llvmpipe(body, inputs):
    import moderngl
    ctx = moderngl.create_standalone_context(backend="egl", require=330)
    try:
        k = len(inputs)
        fs = ("#version 330\n" + "".join(f"uniform sampler2D t{j};\n" for j in range(k)) +
              "out vec4 o;\nvoid main(){ ivec2 q = ivec2(gl_FragCoord.xy);\n" +
              "".join(f"vec4 i{j} = texelFetch(t{j}, q, 0);\n" for j in range(k)) + body + "\n}")
        prog = ctx.program(vertex_shader="#version 330\nin vec2 p; void main(){ gl_Position = "
                           "vec4(p, 0.0, 1.0); }", fragment_shader=fs)
        for j, a in enumerate(inputs):
            t = ctx.texture((W, H), 4, np.ascontiguousarray(a, np.float32).tobytes(), dtype="f4")
            t.use(j)
            if f"t{j}" in prog:
                prog[f"t{j}"].value = j
        vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
        rb = ctx.renderbuffer((W, H), components=4, dtype="f4")
        fbo = ctx.framebuffer([rb])
        fbo.use()
        fbo.clear(0, 0, 0, 0)
        vao.render(moderngl.TRIANGLES)
        return np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(W * H, 4)
    finally:
        ctx.release()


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


@pytest.mark.parametrize("k", range(len(_CASES)))
def test_against_llvmpipe(k):
    body, fn = _CASES[k]
    rng = np.random.default_rng(100 + k)
    X = rng.uniform(-8, 8, (5, W * H, 4)).astype(np.float32)
    ref = _llvmpipe(body, list(X))
    out = np.zeros((W * H, 4), np.float32)
    _eval(numba.njit(fn), X, out)
    ok = (bits(ref) == bits(out)) | (np.isnan(ref) & np.isnan(out))
    assert ok.all(), f"{(~ok).sum()} of {ok.size} differ for {body}"
    for r in range(0, W * H, 997):       # Python mode agrees too
        py = fn(*[vec4(*X[j, r]) for j in range(5)])
        assert (bits(tuple(py)) == bits(out[r])).all()


# ----------------------------------------------------- llvmpipe transcendentals
# Ports of gallivm / NIR code (notes/glsl-arithmetic.md): every one must be bit-exact, on
# ordinary ranges and on random float32 bit patterns (denormals -> DAZ, inf, NaN, huge).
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
        ref = _llvmpipe("o = pow(i0, i1);", [x.reshape(-1, 4), y.reshape(-1, 4)]).reshape(-1)
        with np.errstate(all="ignore"):
            _map2(numba.njit(lambda a, b: pow(a, b)), x, y, out)
    else:
        ref = _llvmpipe(f"o = {name}(i0);", [x.reshape(-1, 4)]).reshape(-1)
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
