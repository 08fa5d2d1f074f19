"""Model of Mesa 22.3.6 llvmpipe's colour blending into RGBA8 (and float) colour
attachments, checked bit-exactly against llvmpipe.

Standalone: numpy + moderngl only (ctypes from the standard library reaches
glBlendColor / glBlendFuncSeparatei / glDisablei, which moderngl does not wrap).
Running it renders every configuration on llvmpipe (headless EGL) and prints the
agreement and ablation tables.

    python blending.py            # full run
    python blending.py --quick    # fewer pixels / configurations

Sources (mesa-22.3.6-1+deb12u1): src/gallium/drivers/llvmpipe/lp_bld_blend_aos.c,
lp_bld_blend.c, lp_state_fs.c (generate_unswizzled_blend),
src/gallium/auxiliary/gallivm/lp_bld_arit.c, src/mesa/state_tracker/st_atom_blend.c.
See notes/llvmpipe-blending.md.
"""
from __future__ import annotations

import ctypes
import itertools
import sys
import time
import warnings

import numpy as np

F32 = np.float32
QUICK = "--quick" in sys.argv
warnings.simplefilter("ignore", RuntimeWarning)

# --------------------------------------------------------------------------
# GL enums
# --------------------------------------------------------------------------
ZERO, ONE = 0x0000, 0x0001
SRC_COLOR, ONE_MINUS_SRC_COLOR = 0x0300, 0x0301
SRC_ALPHA, ONE_MINUS_SRC_ALPHA = 0x0302, 0x0303
DST_ALPHA, ONE_MINUS_DST_ALPHA = 0x0304, 0x0305
DST_COLOR, ONE_MINUS_DST_COLOR = 0x0306, 0x0307
SRC_ALPHA_SATURATE = 0x0308
CONSTANT_COLOR, ONE_MINUS_CONSTANT_COLOR = 0x8001, 0x8002
CONSTANT_ALPHA, ONE_MINUS_CONSTANT_ALPHA = 0x8003, 0x8004
FACTORS = {
    "ZERO": ZERO, "ONE": ONE, "SRC_COLOR": SRC_COLOR, "1-SRC_COLOR": ONE_MINUS_SRC_COLOR,
    "SRC_ALPHA": SRC_ALPHA, "1-SRC_ALPHA": ONE_MINUS_SRC_ALPHA, "DST_ALPHA": DST_ALPHA,
    "1-DST_ALPHA": ONE_MINUS_DST_ALPHA, "DST_COLOR": DST_COLOR, "1-DST_COLOR": ONE_MINUS_DST_COLOR,
    "SRC_ALPHA_SATURATE": SRC_ALPHA_SATURATE, "CONSTANT_COLOR": CONSTANT_COLOR,
    "1-CONSTANT_COLOR": ONE_MINUS_CONSTANT_COLOR, "CONSTANT_ALPHA": CONSTANT_ALPHA,
    "1-CONSTANT_ALPHA": ONE_MINUS_CONSTANT_ALPHA,
}
FNAME = {v: k for k, v in FACTORS.items()}
FUNC_ADD, FUNC_SUBTRACT, FUNC_REVERSE_SUBTRACT, MIN, MAX = 0x8006, 0x800A, 0x800B, 0x8007, 0x8008
EQUATIONS = {"ADD": FUNC_ADD, "SUB": FUNC_SUBTRACT, "RSUB": FUNC_REVERSE_SUBTRACT, "MIN": MIN, "MAX": MAX}
ENAME = {v: k for k, v in EQUATIONS.items()}
GL_BLEND, GL_DITHER = 0x0BE2, 0x0BD0


# --------------------------------------------------------------------------
# the model: RGBA8
# --------------------------------------------------------------------------
def to_unorm8(c):
    """float32 -> unorm8 as llvmpipe converts the fragment colour and the blend colour (same code with blending
    on or off; = pipeline/fragment/pixel_formats.to_unorm8): v = float32(c * 255); NaN -> 0; clamp to
    [0, 255] (so +inf, 1e30 -> 255, -inf -> 0); round half to even."""
    with np.errstate(all="ignore"):
        v = np.asarray(c, F32) * F32(255.0)
    v = np.where(v > 0, v, F32(0))                 # NaN -> 0
    v = np.where(v < 255, v, F32(255))
    return np.rint(v).astype(np.int32)


def mul_norm(a, b):
    """lp_build_mul_norm (lp_bld_arit.c) on 16-bit lanes: (ab + (ab >> 8) + 128) >> 8."""
    ab = np.asarray(a, np.int32) * np.asarray(b, np.int32)
    return (ab + (ab >> 8) + 128) >> 8


def _factor8(f, ch, s, d, c):
    """The 8-bit factor for channel ch (0..3) of GL factor f; s, d, c are (N, 4) int arrays (converted source,
    stored destination, converted blend colour)."""
    n = s.shape[0]
    if f == ZERO:
        return np.zeros(n, np.int32)
    if f == ONE:
        return None                         # lp_build_mul(x, one) returns x: exact, no multiply
    if f == SRC_ALPHA_SATURATE:
        if ch == 3:
            return None                     # ONE for the alpha channel
        return np.minimum(s[:, 3], 255 - d[:, 3])
    base = {SRC_COLOR: s[:, ch], ONE_MINUS_SRC_COLOR: s[:, ch], SRC_ALPHA: s[:, 3],
            ONE_MINUS_SRC_ALPHA: s[:, 3], DST_COLOR: d[:, ch], ONE_MINUS_DST_COLOR: d[:, ch],
            DST_ALPHA: d[:, 3], ONE_MINUS_DST_ALPHA: d[:, 3], CONSTANT_COLOR: c[:, ch],
            ONE_MINUS_CONSTANT_COLOR: c[:, ch], CONSTANT_ALPHA: c[:, 3],
            ONE_MINUS_CONSTANT_ALPHA: c[:, 3]}[f]
    inverse = f in (ONE_MINUS_SRC_COLOR, ONE_MINUS_SRC_ALPHA, ONE_MINUS_DST_COLOR, ONE_MINUS_DST_ALPHA,
                    ONE_MINUS_CONSTANT_COLOR, ONE_MINUS_CONSTANT_ALPHA)
    return 255 - base if inverse else base


def blend_rgba8(src, dst, const, rs, rd, as_, ad, er, ea, mask=(True,) * 4, rule="llvmpipe"):
    """src: (N, 4) float32 fragment colours; dst: (N, 4) uint8 stored; const: (4,) float32 blend colour.
    Returns the (N, 4) uint8 stored result. rule selects the model or an ablation."""
    src = np.asarray(src, F32)
    d = dst.astype(np.int32)
    n = src.shape[0]
    s = to_unorm8(src)
    c = np.broadcast_to(to_unorm8(np.asarray(const, F32)), (n, 4))
    if rule == "factors_from_float":
        sf = np.where(np.isnan(src), F32(0), src)
    out = np.empty((n, 4), np.int32)
    for ch in range(4):
        fs, fd, eq = (rs, rd, er) if ch < 3 else (as_, ad, ea)
        if rule != "minmax_use_factors" and eq in (MIN, MAX):
            fs = fd = ONE                  # st_atom_blend.c: MIN/MAX force factors ONE/ONE
        if rule == "factors_from_float":
            # plausible wrong rule: whole blend in float32 on the unconverted colour, one final conversion
            df = d / F32(255.0)
            cf = np.broadcast_to(np.asarray(const, F32), (n, 4))

            def ff(f):
                if f == ZERO: return F32(0)
                if f == ONE: return F32(1)
                if f == SRC_ALPHA_SATURATE:
                    return F32(1) if ch == 3 else np.minimum(sf[:, 3], 1 - df[:, 3])
                b = {SRC_COLOR: sf[:, ch], SRC_ALPHA: sf[:, 3], DST_COLOR: df[:, ch], DST_ALPHA: df[:, 3],
                     CONSTANT_COLOR: cf[:, ch], CONSTANT_ALPHA: cf[:, 3]}
                return b[f] if f in b else F32(1) - b[f - 1]
            ts, td = sf[:, ch] * ff(fs), df[:, ch] * ff(fd)
            r = {FUNC_ADD: ts + td, FUNC_SUBTRACT: ts - td, FUNC_REVERSE_SUBTRACT: td - ts,
                 MIN: np.minimum(sf[:, ch], df[:, ch]), MAX: np.maximum(sf[:, ch], df[:, ch])}[eq]
            out[:, ch] = to_unorm8(r.astype(F32))
            continue
        a, b = _factor8(fs, ch, s, d, c), _factor8(fd, ch, s, d, c)
        if rule == "one_is_multiply":
            a = np.full(n, 255) if a is None else a
            b = np.full(n, 255) if b is None else b

        def mul(x, f):
            if f is None:
                return x
            if rule == "round_div255":
                return (2 * x * f + 255) // 510
            if rule == "trunc_div255":
                return x * f // 255
            if rule == "shift8":
                return (x * f + 128) >> 8
            return mul_norm(x, f)
        ts, td = mul(s[:, ch], a), mul(d[:, ch], b)
        if rule == "no_saturation":
            r = {FUNC_ADD: ts + td, FUNC_SUBTRACT: ts - td, FUNC_REVERSE_SUBTRACT: td - ts,
                 MIN: np.minimum(ts, td), MAX: np.maximum(ts, td)}[eq] & 255
        else:
            r = {FUNC_ADD: np.minimum(ts + td, 255), FUNC_SUBTRACT: np.maximum(ts - td, 0),
                 FUNC_REVERSE_SUBTRACT: np.maximum(td - ts, 0),
                 MIN: np.minimum(ts, td), MAX: np.maximum(ts, td)}[eq]
        out[:, ch] = r
    m = np.array(mask, bool)
    return np.where(m[None, :], out, d).astype(np.uint8)


# --------------------------------------------------------------------------
# the model: float render targets (RGBA32F; RGBA16F stores the float32 result rounded to half)
# --------------------------------------------------------------------------
def blend_float(src, dst, const, rs, rd, as_, ad, er, ea, mask=(True,) * 4, rule="llvmpipe", daz=True):
    """src, dst: (N, 4) float32; const: (4,) float32. All arithmetic float32: no clamp, no fma, minps/maxps
    NaN behaviour. daz: denormals flushed (RGBA32F); False for RGBA16F, where lp_state_fs.c:2458-2461 turns
    DAZ/FTZ off around the blend. Returns float32; an RGBA16F target stores to_half_rz(result)."""
    global _DAZ
    _DAZ = daz
    s = np.asarray(src, F32)
    d = np.asarray(dst, F32)
    n = s.shape[0]
    c = np.broadcast_to(np.asarray(const, F32), (n, 4))
    if er in (MIN, MAX):                              # st_atom_blend.c:241-245
        rs = rd = ONE
    if ea in (MIN, MAX):
        as_ = ad = ONE
    same = (rs == rd and as_ == ad)                   # lp_bld_blend_aos.c:372 rgb_alpha_same
    out = np.empty((n, 4), F32)

    def side(frgb, fa):
        """'zero' / 'one' when the whole factor vector is that constant (term dropped / identity)."""
        if frgb == fa and frgb in (ZERO, ONE):
            return "zero" if frgb == ZERO else "one"
        return None

    with np.errstate(all="ignore"):
        for ch in range(4):
            fs, fd, eq = (rs, rd, er) if ch < 3 else (as_, ad, ea)

            def fval(f):
                if f == ZERO: return F32(0)
                if f == ONE: return None
                if f == SRC_ALPHA_SATURATE:
                    if ch == 3: return None
                    return _minps(s[:, 3], fsub(F32(1), d[:, 3]))
                b = {SRC_COLOR: s[:, ch], SRC_ALPHA: s[:, 3], DST_COLOR: d[:, ch], DST_ALPHA: d[:, 3],
                     CONSTANT_COLOR: c[:, ch], CONSTANT_ALPHA: c[:, 3]}
                return b[f] if f in b else fsub(F32(1), b[f - 1])

            def term(x, f, sd):
                if sd == "zero" and rule != "multiply_by_zero":
                    return None                                # lp_build_mul returns the constant zero
                if sd == "one":
                    return x                                   # lp_build_mul(x, one) returns x
                v = fval(f)                                    # a per-channel mix: a real fmul, even by 1.0
                return fmul(x, F32(1) if v is None else v)
            ssrc, sdst = side(rs, as_), side(rd, ad)
            if same and eq in (FUNC_ADD, FUNC_SUBTRACT, FUNC_REVERSE_SUBTRACT) and rule != "separate":
                # lp_bld_blend.c:237-244: (src op dst) * factor
                r = {FUNC_ADD: fadd(s[:, ch], d[:, ch]), FUNC_SUBTRACT: fsub(s[:, ch], d[:, ch]),
                     FUNC_REVERSE_SUBTRACT: fsub(d[:, ch], s[:, ch])}[eq]
                t = term(r, fs, ssrc)
                out[:, ch] = 0 if t is None else t
                continue
            ts, td = term(s[:, ch], fs, ssrc), term(d[:, ch], fd, sdst)
            z = np.zeros(n, F32)
            if eq == FUNC_ADD:
                r = z if ts is None and td is None else ts if td is None else td if ts is None else fadd(ts, td)
                if rule == "fma" and ts is not None and td is not None and fs not in (ZERO, ONE):
                    v = fval(fs)
                    r = ftz((ftz(s[:, ch]).astype(np.float64) * ftz(v) + td).astype(F32))
            elif eq == FUNC_SUBTRACT:
                r = (z if ts is None else ts) if td is None else (fsub(z, td) if ts is None else fsub(ts, td))
            elif eq == FUNC_REVERSE_SUBTRACT:
                r = (z if td is None else td) if ts is None else (fsub(z, ts) if td is None else fsub(td, ts))
            elif eq == MIN:
                r = _minps(s[:, ch], d[:, ch])
            else:
                r = _maxps(s[:, ch], d[:, ch])
            out[:, ch] = r
    m = np.array(mask, bool)
    return np.where(m[None, :], out, d).astype(F32)


def to_half_rz(x):
    """lp_build_float_to_half (lp_bld_conv.c:160): vcvtps2ph with imm 3 = round toward zero."""
    x = np.asarray(x, F32)
    with np.errstate(all="ignore"):
        h = x.astype(np.float16)
        over = np.abs(h.astype(F32)) > np.abs(x)
        h = np.where(over, np.nextafter(h, np.float16(0)), h).astype(np.float16)
    return h


_DAZ = True


def ftz(x):
    """llvmpipe runs with MXCSR DAZ|FTZ: denormal operands and results of float ops are +-0."""
    x = np.asarray(x, F32)
    if not _DAZ:
        return x
    return np.where(np.abs(x) < F32(2.0**-126), np.copysign(F32(0), x), x).astype(F32)


def fadd(a, b):
    return ftz(ftz(a) + ftz(b))


def fsub(a, b):
    return ftz(ftz(a) - ftz(b))


def fmul(a, b):
    return ftz(ftz(a) * ftz(b))


def _minps(a, b):
    """x86 minps(a, b) under DAZ: a < b ? a : b (NaN in either -> b)."""
    a, b = ftz(a), ftz(b)
    return np.where(a < b, a, b).astype(F32)


def _maxps(a, b):
    a, b = ftz(a), ftz(b)
    return np.where(a > b, a, b).astype(F32)


# --------------------------------------------------------------------------
# llvmpipe harness
# --------------------------------------------------------------------------
VS = """#version 330
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}"""
FS = """#version 330
uniform sampler2D src;
layout(location = 0) out vec4 o0;
layout(location = 1) out vec4 o1;
void main() {
    vec4 c = texelFetch(src, ivec2(gl_FragCoord.xy), 0);
    o0 = c;
    o1 = c.wzyx;
}"""


class GL:
    def __init__(self, ctx):
        egl = ctypes.CDLL("libEGL.so.1")
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]

        def fn(name, *args):
            p = egl.eglGetProcAddress(name.encode())
            assert p, name
            return ctypes.CFUNCTYPE(None, *args)(p)
        u, f = ctypes.c_uint, ctypes.c_float
        self.BlendColor = fn("glBlendColor", f, f, f, f)
        self.BlendFuncSeparatei = fn("glBlendFuncSeparatei", u, u, u, u, u)
        self.BlendEquationSeparatei = fn("glBlendEquationSeparatei", u, u, u)
        self.Enablei = fn("glEnablei", u, u)
        self.Disablei = fn("glDisablei", u, u)
        self.Enable = fn("glEnable", u)
        self.Disable = fn("glDisable", u)


class Harness:
    def __init__(self):
        import moderngl
        self.mgl = moderngl
        self.ctx = moderngl.create_standalone_context(backend="egl")
        self.gl = GL(self.ctx)
        self.prog = self.ctx.program(vertex_shader=VS, fragment_shader=FS)
        self.vao = self.ctx.vertex_array(self.prog, [])
        self.cache = {}

    def targets(self, w, h, dtype, n_att=1):
        key = (w, h, dtype, n_att)
        if key not in self.cache:
            src = self.ctx.texture((w, h), 4, dtype="f4")
            src.filter = (self.mgl.NEAREST, self.mgl.NEAREST)
            atts = [self.ctx.texture((w, h), 4, dtype=dtype) for _ in range(n_att)]
            fbo = self.ctx.framebuffer(color_attachments=atts)
            self.cache[key] = (src, atts, fbo)
        return self.cache[key]

    def draw(self, src, dsts, cfg, const=(0, 0, 0, 0), dtype="f1", mask=(True,) * 4, scissor=None,
             dither=True, per_rt=None):
        """src: (h, w, 4) float32; dsts: list of (h, w, 4) arrays of the attachment dtype.
        cfg = (rs, rd, as, ad, er, ea). per_rt: optional callable(gl) for per-attachment state.
        Returns the list of (h, w, 4) results."""
        h, w = src.shape[:2]
        stex, atts, fbo = self.targets(w, h, dtype, len(dsts))
        stex.write(np.ascontiguousarray(src, F32).tobytes())
        for a, d in zip(atts, dsts):
            a.write(np.ascontiguousarray(d).tobytes())
        fbo.color_mask = mask if len(dsts) == 1 else [mask] * len(dsts)
        fbo.scissor = scissor
        fbo.use()
        stex.use(0)
        ctx = self.ctx
        ctx.enable(self.mgl.BLEND)
        (self.gl.Enable if dither else self.gl.Disable)(GL_DITHER)
        rs, rd, as_, ad, er, ea = cfg
        ctx.blend_func = (rs, rd, as_, ad)
        ctx.blend_equation = (er, ea)
        self.gl.BlendColor(*[float(x) for x in const])
        if per_rt:
            per_rt(self.gl)
        self.vao.render(self.mgl.TRIANGLES, vertices=3)
        npdt = {"f1": np.uint8, "f4": F32, "f2": np.float16}[dtype]
        res = [np.frombuffer(fbo.read(components=4, dtype=dtype, attachment=i), npdt).reshape(h, w, 4)
               for i in range(len(dsts))]
        fbo.scissor = None
        return res


# --------------------------------------------------------------------------
# test data
# --------------------------------------------------------------------------
SPECIALS = np.array([0.0, -0.0, 1.0, -1.0, 2.0, 1.5, -0.5, np.nan, np.inf, -np.inf, 1e30, -1e30,
                     1e-40, 0.5 / 255, 254.5 / 255, 1.0 + 2**-23, 1.0 - 2**-24, 2.0**31 / 255, 2.0**31 / 256],
                    np.float64).astype(F32)


def random_src(rng, n):
    """float32 colours: exact k/255, halfway (k+0.5)/255 and one-ulp neighbours, uniform, specials."""
    k = rng.integers(0, 256, n)
    exact = (k / 255.0).astype(F32)
    half = ((k + 0.5) / 255.0).astype(F32)
    nb = np.nextafter(half, rng.choice([-np.inf, np.inf], n).astype(F32)).astype(F32)
    uni = rng.random(n).astype(F32)
    wide = rng.uniform(-0.5, 1.5, n).astype(F32)
    spec = rng.choice(SPECIALS, n)
    pick = rng.choice(6, n, p=[0.35, 0.12, 0.08, 0.2, 0.1, 0.15])
    return np.choose(pick, [exact, half, nb, uni, wide, spec]).astype(F32)


def random_const(rng):
    if rng.random() < 0.25:
        return rng.choice(SPECIALS[np.isfinite(SPECIALS)], 4).astype(F32)
    return random_src(rng, 4)


def random_float_dst(rng, n):
    v = random_src(rng, n)
    return np.where(rng.random(n) < 0.3, rng.normal(0, 10, n).astype(F32), v).astype(F32)


ABLATIONS = ["round_div255", "trunc_div255", "shift8", "factors_from_float", "no_saturation",
             "minmax_use_factors", "one_is_multiply"]


# --------------------------------------------------------------------------
# experiments
# --------------------------------------------------------------------------
def run():
    t0 = time.time()
    H = Harness()
    rng = np.random.default_rng(2024)
    fnames = list(FACTORS.values())
    enames = list(EQUATIONS.values())
    rows = []          # (group, configs, channel values, mismatches)
    abl = {a: [0, 0] for a in ABLATIONS}
    w, h = (32, 16) if QUICK else (64, 32)

    def check8(group, cfgs, w=w, h=h, **kw):
        nconf = nval = bad = 0
        worst = None
        for cfg, const in cfgs:
            n = w * h
            src = random_src(rng, n * 4).reshape(h, w, 4)
            dst = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
            got = H.draw(src, [dst], cfg, const=const, **kw)[0].reshape(-1, 4)
            mask = kw.get("mask", (True,) * 4)
            exp = blend_rgba8(src.reshape(-1, 4), dst.reshape(-1, 4), const, *cfg, mask=mask)
            sc = kw.get("scissor")
            if sc is not None:
                x, y, sw, sh = sc
                yy, xx = np.mgrid[0:h, 0:w]
                inside = ((xx >= x) & (xx < x + sw) & (yy >= y) & (yy < y + sh)).reshape(-1)
                exp = np.where(inside[:, None], exp, dst.reshape(-1, 4))
            nb = int((got != exp).sum())
            nconf += 1
            nval += exp.size
            bad += nb
            if nb and worst is None:
                i = np.argwhere(got != exp)[0]
                worst = (cfg, const, src.reshape(-1, 4)[i[0]], dst.reshape(-1, 4)[i[0]], got[i[0]], exp[i[0]])
            if sc is None and "mask" not in kw:
                for a in ABLATIONS:
                    e2 = blend_rgba8(src.reshape(-1, 4), dst.reshape(-1, 4), const, *cfg, rule=a)
                    abl[a][0] += int((got != e2).sum())
                    abl[a][1] += exp.size
        rows.append((group, nconf, nval, bad))
        if worst:
            print("  first mismatch in", group, worst)

    # 1. every (src, dst) factor pair x every equation, same for RGB and alpha (ctx.blend_func 2 values)
    cfgs = [((fs, fd, fs, fd, e, e), random_const(rng)) for fs in fnames for fd in fnames for e in enames]
    if QUICK:
        cfgs = [cfgs[i] for i in rng.choice(len(cfgs), 200, replace=False)]
    check8("RGBA8: 15x15 factor pairs x 5 equations", cfgs)
    # 2. separate RGB / alpha factors and equations (4 + 2 values), random
    nsep = 120 if QUICK else 600
    cfgs = [((*rng.choice(fnames, 4), *rng.choice(enames, 2)), random_const(rng)) for _ in range(nsep)]
    check8("RGBA8: separate RGB/alpha factors + equations", cfgs)
    # 3. colour masks, scissor (partial 4x4 blocks), odd sizes, dither off
    base = [(FACTORS["SRC_ALPHA"], FACTORS["1-SRC_ALPHA"], ONE, ONE_MINUS_SRC_ALPHA, FUNC_ADD, FUNC_ADD),
            (DST_COLOR, SRC_ALPHA_SATURATE, CONSTANT_ALPHA, ONE_MINUS_DST_ALPHA, FUNC_SUBTRACT, MAX)]
    for m in [(True, False, True, False), (False, True, False, True), (False, False, False, True)]:
        check8(f"RGBA8: colour mask {''.join('RGBA'[i] if m[i] else '-' for i in range(4))}",
               [(c, random_const(rng)) for c in base], mask=m)
    check8("RGBA8: scissor 3,5,50x21 (partial blocks)", [(c, random_const(rng)) for c in base],
           scissor=(3, 5, 50, 21) if not QUICK else (3, 5, 21, 9))
    check8("RGBA8: 61x37 framebuffer", [(c, random_const(rng)) for c in base], w=61, h=37)
    check8("RGBA8: GL_DITHER disabled", [(c, random_const(rng)) for c in base], dither=False)

    # 4. exhaustive mul_norm: blend_func (DST_COLOR, ZERO) with s = k/255 over all 256x256 (s8, d8) pairs
    k = np.arange(256)
    S, D = np.meshgrid(k, k)                       # row = d, col = s
    src = np.repeat((S / 255.0).astype(F32)[..., None], 4, -1)
    dst = np.repeat(D.astype(np.uint8)[..., None], 4, -1)
    got = H.draw(src, [dst], (DST_COLOR, ZERO, DST_COLOR, ZERO, FUNC_ADD, FUNC_ADD))[0][..., 0].astype(int)
    mn = mul_norm(S, D)
    rnd = (2 * S * D + 255) // 510
    rows.append(("RGBA8: exhaustive mul_norm (DST_COLOR, ZERO), 65,536 pairs", 1, 65536, int((got != mn).sum())))
    mulnorm_vs_round = int((mn != rnd).sum()), int((got != rnd).sum())

    # 5. per-render-target state (2 attachments; moderngl sets one global state, ctypes sets per buffer)
    def per_rt_func(gl):
        gl.BlendFuncSeparatei(1, ONE_MINUS_DST_COLOR, SRC_ALPHA, ZERO, DST_ALPHA)
        gl.BlendEquationSeparatei(1, FUNC_REVERSE_SUBTRACT, FUNC_ADD)

    def per_rt_off(gl):
        gl.Disablei(GL_BLEND, 1)
    for name, fn_, cfg1, en1 in [("glBlendFuncSeparatei/EquationSeparatei(1, ...)", per_rt_func,
                                  (ONE_MINUS_DST_COLOR, SRC_ALPHA, ZERO, DST_ALPHA, FUNC_REVERSE_SUBTRACT, FUNC_ADD), True),
                                 ("glDisablei(GL_BLEND, 1)", per_rt_off, None, False)]:
        n = w * h
        src = random_src(rng, n * 4).reshape(h, w, 4)
        d0 = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
        d1 = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
        cfg0 = (SRC_ALPHA, ONE_MINUS_SRC_ALPHA, ONE, ONE, FUNC_ADD, FUNC_ADD)
        const = random_const(rng)
        g0, g1 = H.draw(src, [d0, d1], cfg0, const=const, per_rt=fn_)
        s1 = src.reshape(-1, 4)[:, ::-1]
        e0 = blend_rgba8(src.reshape(-1, 4), d0.reshape(-1, 4), const, *cfg0)
        e1 = blend_rgba8(s1, d1.reshape(-1, 4), const, *cfg1) if en1 else to_unorm8(s1).astype(np.uint8)
        bad = int((g0.reshape(-1, 4) != e0).sum() + (g1.reshape(-1, 4) != e1).sum())
        rows.append((f"RGBA8 MRT: {name}", 2, 2 * e0.size, bad))
    H.ctx.enable(H.mgl.BLEND)

    # 6. float render targets
    float_abl = {"separate products when factors equal": [0, 0], "ADD as fma(s, fs, d*fd)": [0, 0],
                 "clamp src to [0,1]": [0, 0], "all-ZERO side still multiplies (x*0)": [0, 0],
                 "no DAZ/FTZ": [0, 0], "blend colour clamped to [0,1]": [0, 0],
                 "RGBA16F: round to nearest even": [0, 0], "RGBA16F: with DAZ/FTZ": [0, 0]}
    for dtype in ("f4", "f2"):
        nconf = nval = bad = 0
        first = None
        cfgs = [((fs, fd, fs, fd, e, e), random_const(rng)) for fs in fnames for fd in fnames for e in enames]
        if QUICK:
            cfgs = [cfgs[i] for i in rng.choice(len(cfgs), 150, replace=False)]
        else:
            cfgs = [cfgs[i] for i in rng.choice(len(cfgs), 700, replace=False)]
        cfgs += [((*rng.choice(fnames, 4), *rng.choice(enames, 2)), random_const(rng))
                 for _ in range(60 if QUICK else 300)]
        fw, fh = (16, 16) if QUICK else (32, 32)
        for cfg, const in cfgs:
            n = fw * fh
            src = random_src(rng, n * 4).reshape(fh, fw, 4)
            dst = random_float_dst(rng, n * 4).reshape(fh, fw, 4)
            if dtype == "f2":
                with np.errstate(all="ignore"):
                    dst = dst.astype(np.float16)
            got = H.draw(src, [dst], cfg, const=const, dtype=dtype)[0].reshape(-1, 4)
            d32 = dst.reshape(-1, 4).astype(F32)
            exp = blend_float(src.reshape(-1, 4), d32, const, *cfg, daz=dtype == "f4")

            def cmp(e, detail=False):
                if dtype == "f2":
                    e = to_half_rz(e)
                    gb, eb = got.view(np.uint16), e.view(np.uint16)
                else:
                    gb, eb = got.view(np.uint32), e.view(np.uint32)
                bad_ = (gb != eb) & ~(np.isnan(got) & np.isnan(e))
                return (bad_, e) if detail else int(bad_.sum())
            badm, ebits = cmp(exp, True)
            nb = int(badm.sum())
            if nb and first is None:
                i = np.argwhere(badm)[0]
                first = (FNAME.get(cfg[0]), cfg, const, src.reshape(-1, 4)[i[0]], d32[i[0]], got[i[0]],
                         ebits[i[0]], i[1])
            nconf += 1
            nval += exp.size
            bad += nb
            s2 = src.reshape(-1, 4)
            if dtype == "f4":
                fa = float_abl
                fa["separate products when factors equal"][0] += cmp(blend_float(s2, d32, const, *cfg, rule="separate"))
                fa["ADD as fma(s, fs, d*fd)"][0] += cmp(blend_float(s2, d32, const, *cfg, rule="fma"))
                fa["clamp src to [0,1]"][0] += cmp(blend_float(
                    np.clip(np.nan_to_num(s2, nan=0), 0, 1), d32, const, *cfg))
                fa["all-ZERO side still multiplies (x*0)"][0] += cmp(blend_float(
                    s2, d32, const, *cfg, rule="multiply_by_zero"))
                fa["no DAZ/FTZ"][0] += cmp(blend_float(s2, d32, const, *cfg, daz=False))
                fa["blend colour clamped to [0,1]"][0] += cmp(blend_float(s2, d32, np.clip(const, 0, 1), *cfg))
                for kk in fa:
                    if not kk.startswith("RGBA16F"):
                        fa[kk][1] += exp.size
            else:
                e2 = blend_float(s2, d32, const, *cfg, daz=False)
                with np.errstate(all="ignore"):
                    rne = e2.astype(np.float16)
                float_abl["RGBA16F: round to nearest even"][0] += int(
                    ((got.view(np.uint16) != rne.view(np.uint16)) & ~(np.isnan(got) & np.isnan(rne))).sum())
                float_abl["RGBA16F: with DAZ/FTZ"][0] += cmp(blend_float(s2, d32, const, *cfg, daz=True))
                for kk in ("RGBA16F: round to nearest even", "RGBA16F: with DAZ/FTZ"):
                    float_abl[kk][1] += exp.size
        rows.append((f"{'RGBA32F' if dtype == 'f4' else 'RGBA16F'}: factor pairs + separate", nconf, nval, bad))
        if first:
            print("  first mismatch", dtype, first)

    # ---------------------------------------------------------------- report
    print(f"\n| case | configs | channel values | mismatches |\n|---|---:|---:|---:|")
    for g, c, v, b in rows:
        print(f"| {g} | {c} | {v:,} | {b:,} |")
    print(f"\nmul_norm vs round(ab/255): differ on {mulnorm_vs_round[0]} of 65,536 pairs; "
          f"llvmpipe vs round(ab/255): {mulnorm_vs_round[1]} mismatches")
    print("\n| ablation (RGBA8: factor matrix, separate, 61x37, dither off) | mismatches | of |\n|---|---:|---:|")
    for a, (b, t) in abl.items():
        print(f"| {a} | {b:,} | {t:,} |")
    print("\n| ablation (float targets) | mismatches | of |\n|---|---:|---:|")
    for a, (b, t) in float_abl.items():
        print(f"| {a} | {b:,} | {t:,} |")
    print(f"\n{time.time() - t0:.1f} s")
    return sum(r[3] for r in rows)


if __name__ == "__main__":
    sys.exit(1 if run() else 0)
