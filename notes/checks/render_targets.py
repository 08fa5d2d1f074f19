"""Model of how Mesa 22.3.6 llvmpipe writes fragment-shader outputs into every colour-attachment format
moderngl offers (f1/f2/f4/u1/u2/u4/i1/i2/i4 x 1-4 components, renderbuffer or texture), and of the
operations around them (MRT, colour masks, blending per format, clear, read conversions, copy_framebuffer),
checked bit-exactly against llvmpipe through moderngl on headless EGL.

numpy + moderngl; imports the sibling notes/checks/blending.py (its RGBA8 and float blend models, and its
ctypes glBlendColor, which moderngl does not wrap).

    python render_targets.py            # full campaign (about a minute)
    python render_targets.py --quick    # a few seconds
    options: --seed=N (another random campaign), --only=outputs|mrt|blend|clear|read|copy

Prints one table row per configuration group (values compared, mismatches) and the ablation table;
exits 1 on any mismatch of the model. See notes/llvmpipe-render-targets.md.

Sources (mesa-22.3.6-1+deb12u1): src/gallium/drivers/llvmpipe/lp_state_fs.c (generate_unswizzled_blend,
convert_from_blend_type, make_variant_key), src/gallium/auxiliary/gallivm/lp_bld_conv.c (lp_build_conv,
lp_build_float_to_half), src/gallium/auxiliary/util/u_format*.c, src/mesa/main/readpix.c,
src/mesa/state_tracker/st_cb_readpixels.c, st_cb_clear.c, st_cb_blit.c.
"""
from __future__ import annotations

import sys
import time
import warnings

import numpy as np

F32 = np.float32
QUICK = "--quick" in sys.argv
warnings.simplefilter("ignore", RuntimeWarning)

DTYPES = ["f1", "f2", "f4", "u1", "u2", "u4", "i1", "i2", "i4"]
NP = {"f1": np.uint8, "f2": np.float16, "f4": np.float32, "u1": np.uint8, "u2": np.uint16, "u4": np.uint32,
      "i1": np.int8, "i2": np.int16, "i4": np.int32}
BITS = {1: np.uint8, 2: np.uint16, 4: np.uint32}
IS_INT = {d: d[0] in "ui" for d in DTYPES}


# ======================================================================================================
# 1. the model: shader output (float32 bits or int32 bits per channel) -> stored channel
# ======================================================================================================
def to_unorm8(x):
    """float32 -> unorm8 for R8/RG8/RGB8/RGBA8 (lp_build_conv generic path: max(x, 0) with maxps (NaN -> 0),
    min(x, 1), then x*(255/256) + 2^15 and the low 8 mantissa bits, which equals round_half_even(x*255f)
    on every float in [0, 1] (checked exhaustively offline))."""
    x = np.asarray(x, F32)
    v = np.where(x > 0, x, F32(0))                 # maxps(x, 0): NaN and negatives -> 0
    v = np.where(v < 1, v, F32(1))                 # minps(v, 1): +inf, huge -> 1
    return np.rint(v * F32(255)).astype(np.uint8)


def to_half_rz(x):
    """float32 -> binary16 as vcvtps2ph imm 3 (round toward zero), denormals NOT flushed on output
    (lp_state_fs.c turns DAZ/FTZ off for 'smallfloat' targets): finite |x| >= 65504 -> +-65504, inf stays
    inf, half subnormals kept, float32 denormal inputs -> +-0 (they are below half's range anyway);
    NaN -> sign | 0x7e00 | mantissa >> 13 (quiet bit set, payload truncated)."""
    x = np.asarray(x, F32)
    h = x.astype(np.float16)                       # round to nearest even, then step toward zero if it grew
    over = np.abs(h.astype(F32)) > np.abs(x)
    h = np.where(over, np.nextafter(h, np.float16(0)), h).astype(np.float16)
    hb = h.view(np.uint16).copy()
    u = x.view(np.uint32)
    nan = np.isnan(x)
    hb[nan] = (((u[nan] >> 16) & 0x8000) | 0x7E00 | ((u[nan] >> 13) & 0x3FF)).astype(np.uint16)
    return hb.view(np.float16)


def store_channel(dtype, bits32, rule="llvmpipe"):
    """bits32: uint32 array, the shader output's channel (float bits for f*, int bits for u*/i*).
    Returns the stored channel as the format's numpy dtype."""
    bits32 = np.asarray(bits32, np.uint32)
    if dtype == "f1":
        x = bits32.view(F32)
        if rule == "cvtps2dq_path":               # the lp_build_conv 8-bit special case (not what runs)
            v = np.rint(x.astype(np.float64) * 255)
            v = np.where(np.isfinite(v) & (np.abs(v) < 2**31), v, -2**31)
            return np.clip(v, 0, 255).astype(np.uint8)
        return to_unorm8(x)
    if dtype == "f2":
        x = bits32.view(F32)
        if rule == "half_rne":
            return x.astype(np.float16)
        if rule == "half_daz":
            x = np.where(np.abs(x) < F32(2.0**-126), np.copysign(F32(0), x), x).astype(F32)
        h = to_half_rz(x)
        if rule == "half_ftz_out":
            h = np.where(np.abs(h) < np.float16(2.0**-14), np.copysign(np.float16(0), h), h).astype(np.float16)
        return h
    if dtype == "f4":
        return bits32.view(F32)
    if dtype == "u4" or dtype == "i4":
        return bits32.view(NP[dtype])
    if rule == "wrap":                             # plausible wrong rule: truncate to the low bits
        return bits32.astype(NP[dtype])
    if dtype[0] == "u":                            # unsigned min then pack: clamp as unsigned 32-bit
        hi = 255 if dtype == "u1" else 65535
        return np.minimum(bits32, hi).astype(NP[dtype])
    s = bits32.view(np.int32)                      # signed saturate (packssdw / packsswb, or max/min)
    lo, hi = (-128, 127) if dtype == "i1" else (-32768, 32767)
    return np.clip(s, lo, hi).astype(NP[dtype])


def stored_pixels(dtype, comps, out_bits, n_out):
    """out_bits: (N, 4) uint32 shader output channels; n_out: the output's component count (1-4).
    Channels the shader does not write are 0 (the NIR output store is zero-initialised, lp_build_alloca).
    Returns (N, comps) stored values."""
    ob = np.array(out_bits, np.uint32)
    ob[:, n_out:] = 0
    return np.stack([store_channel(dtype, ob[:, c]) for c in range(comps)], 1)


# ======================================================================================================
# test values
# ======================================================================================================
FLOAT_SPECIALS = np.array(
    [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 255.0, np.inf, -np.inf, 1e30, -1e30, 3.4028235e38, 2.0**31 / 255,
     2.0**31, 2.0**24, 0.5 / 255, 1.5 / 255, 254.5 / 255, 1.0 + 2**-23, 1.0 - 2**-24, 1e-40, -1e-40,
     2.0**-126, 65504.0, 65519.99, 65520.0, 65536.0, -65520.0, 2.0**-14, 2.0**-24, 2.0**-25, 3 * 2.0**-25,
     2.0**-15 + 2.0**-25, 6e-8, 1e-5, -1e-5, 1.0009765625, 1.00048828125, 2049.0, 4097.0], np.float64).astype(F32)


def random_float_bits(rng, n):
    """uint32 bit patterns of float32 values: k/255 and (k+0.5)/255 with one-ulp neighbours, uniform ranges,
    specials, half-float ties (midpoints between adjacent halves, +-1 ulp), half subnormals, float32
    denormals, NaNs with random payloads and signs, and raw random bits."""
    k = rng.integers(0, 256, n)
    exact = (k / 255.0).astype(F32)
    half = ((k + 0.5) / 255.0).astype(F32)
    nb = np.nextafter(half, rng.choice([-np.inf, np.inf], n).astype(F32)).astype(F32)
    uni = rng.random(n).astype(F32)
    wide = rng.uniform(-3, 4, n).astype(F32)
    big = (rng.choice([-1, 1], n) * 2.0 ** rng.uniform(-30, 40, n)).astype(F32)
    spec = rng.choice(FLOAT_SPECIALS, n)
    hb = rng.integers(0, 0x7C00, n).astype(np.uint16).view(np.float16).astype(F32)
    hb2 = np.nextafter(hb.astype(np.float16), np.float16(np.inf)).astype(F32)
    tie = ((hb.astype(np.float64) + hb2.astype(np.float64)) / 2).astype(F32)
    tie = np.where(rng.random(n) < 0.5, tie, np.nextafter(tie, rng.choice([-np.inf, np.inf], n).astype(F32)))
    tie = (tie * rng.choice([-1, 1], n)).astype(F32)
    hsub = (rng.uniform(-2.0**-14, 2.0**-14, n)).astype(F32)
    den = (rng.integers(1, 1 << 23, n, dtype=np.uint32) | (rng.integers(0, 2, n, dtype=np.uint32) << 31)).view(F32)
    nan = (np.uint32(0x7F800000) | rng.integers(1, 1 << 23, n, dtype=np.uint32)
           | (rng.integers(0, 2, n, dtype=np.uint32) << 31)).view(F32)
    raw = rng.integers(0, 2**32, n, dtype=np.uint64).astype(np.uint32).view(F32)
    groups = [exact, half, nb, uni, wide, big, spec, tie, hsub, den, nan, raw]
    p = np.array([12, 8, 8, 8, 8, 8, 14, 12, 6, 4, 4, 8], float)
    pick = rng.choice(len(groups), n, p=p / p.sum())
    return np.choose(pick, groups).astype(F32).view(np.uint32)


INT_SPECIALS = np.array([0, 1, 2, 126, 127, 128, 129, 254, 255, 256, 257, 32766, 32767, 32768, 32769, 65534,
                         65535, 65536, 65537, 2**31 - 1, 2**31, 2**31 + 1, 2**32 - 1, 2**32 - 2, 2**32 - 127,
                         2**32 - 128, 2**32 - 129, 2**32 - 32768, 2**32 - 32769, 2**32 - 65535, 2**32 - 65536],
                        np.uint64).astype(np.uint32)


def random_int_bits(rng, n):
    spec = rng.choice(INT_SPECIALS, n)
    near = (rng.choice(INT_SPECIALS, n).astype(np.int64) + rng.integers(-3, 4, n)).astype(np.uint32)
    small = rng.integers(-70000, 70000, n).astype(np.uint32)
    raw = rng.integers(0, 2**32, n, dtype=np.uint64).astype(np.uint32)
    pick = rng.choice(4, n, p=[0.3, 0.3, 0.25, 0.15])
    return np.choose(pick, [spec, near, small, raw]).astype(np.uint32)


def float_bits_equal(dtype, got, exp):
    """Bit comparison of stored values; for f2 and f4 NaNs are compared bit for bit too."""
    if dtype in ("f2", "f4"):
        return got.view(BITS[got.itemsize]) == exp.view(BITS[exp.itemsize])
    return got == exp


# ======================================================================================================
# llvmpipe harness
# ======================================================================================================
VS = """#version 330
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}"""
GLSL_OUT = {("f", 1): "float", ("f", 2): "vec2", ("f", 3): "vec3", ("f", 4): "vec4",
            ("i", 1): "int", ("i", 2): "ivec2", ("i", 3): "ivec3", ("i", 4): "ivec4",
            ("u", 1): "uint", ("u", 2): "uvec2", ("u", 3): "uvec3", ("u", 4): "uvec4"}
SWZ = {1: ".x", 2: ".xy", 3: ".xyz", 4: ""}


class Harness:
    def __init__(self, size):
        import moderngl
        self.mgl = moderngl
        self.ctx = moderngl.create_standalone_context(backend="egl", require=330)
        self.W, self.H = size
        self.srcs = []
        self.progs = {}
        self.att_cache = {}

    def src_tex(self, i):
        while len(self.srcs) <= i:
            t = self.ctx.texture((self.W, self.H), 4, dtype="u4")
            t.filter = (self.mgl.NEAREST, self.mgl.NEAREST)
            self.srcs.append(t)
        return self.srcs[i]

    def program(self, outs):
        """outs: list of (location, kind 'f'|'i'|'u', n components) -> a VAO whose output at each location
        is the raw bits of source texture i (uintBitsToFloat / ivec / uvec)."""
        key = tuple(outs)
        if key not in self.progs:
            decl, body, unis = [], [], []
            for j, (loc, kind, n) in enumerate(outs):
                unis.append(f"uniform usampler2D s{j};")
                decl.append(f"layout(location = {loc}) out {GLSL_OUT[(kind, n)]} o{j};")
                b = f"texelFetch(s{j}, ivec2(gl_FragCoord.xy), 0){SWZ[n]}"
                conv = {"f": f"uintBitsToFloat({b})", "i": f"{GLSL_OUT[('i', n)]}({b})", "u": b}[kind]
                body.append(f"    o{j} = {conv};")
            fs = "#version 330\n" + "\n".join(unis + decl) + "\nvoid main() {\n" + "\n".join(body) + "\n}\n"
            p = self.ctx.program(vertex_shader=VS, fragment_shader=fs)
            for j in range(len(outs)):
                if f"s{j}" in p:
                    p[f"s{j}"].value = j
            self.progs[key] = self.ctx.vertex_array(p, [])
        return self.progs[key]

    def attachment(self, dtype, comps, rb, tag=0):
        key = (dtype, comps, rb, tag)
        if key not in self.att_cache:
            size = (self.W, self.H)
            a = (self.ctx.renderbuffer(size, comps, dtype=dtype) if rb else
                 self.ctx.texture(size, comps, dtype=dtype))
            self.att_cache[key] = a
        return self.att_cache[key]

    def framebuffer(self, atts):
        return self.ctx.framebuffer(color_attachments=atts)

    def draw(self, fbo, outs, srcs, vertices=3):
        for j, s in enumerate(srcs):
            t = self.src_tex(j)
            t.write(np.ascontiguousarray(s, np.uint32).tobytes())
            t.use(j)
        vao = self.program(outs)
        fbo.use()
        vao.render(self.mgl.TRIANGLES, vertices=vertices)

    def read(self, fbo, i, dtype, comps):
        raw = fbo.read(components=comps, dtype=dtype, attachment=i)
        return np.frombuffer(raw, NP[dtype]).reshape(-1, comps)


# ======================================================================================================
# experiments
# ======================================================================================================
class Report:
    def __init__(self):
        self.rows = []           # (section, group, configs, values, mismatches)
        self.abl = {}            # name -> [mismatches, values]
        self.first = {}
        self.undef = {}          # GL-undefined cases: name -> [differing from the stated guess, values]

    def add(self, section, group, nconf, nval, bad, example=None):
        for r in self.rows:
            if r[0] == section and r[1] == group:
                r[2] += nconf; r[3] += nval; r[4] += bad
                break
        else:
            self.rows.append([section, group, nconf, nval, bad])
        if bad and example is not None and (section, group) not in self.first:
            self.first[(section, group)] = example

    def undefined(self, name, bad, nval):
        a = self.undef.setdefault(name, [0, 0])
        a[0] += bad; a[1] += nval

    def ablate(self, name, bad, nval):
        a = self.abl.setdefault(name, [0, 0])
        a[0] += bad; a[1] += nval


def kind_of(dtype):
    return {"f": "f", "u": "u", "i": "i"}[dtype[0]]


def src_bits(rng, kind, n):
    return (random_float_bits(rng, n * 4) if kind == "f" else random_int_bits(rng, n * 4)).reshape(n, 4)


def compare(rep, section, group, dtype, got, exp, info):
    eq = float_bits_equal(dtype, got, exp)
    bad = int((~eq).sum())
    ex = None
    if bad:
        i = np.argwhere(~eq)[0]
        ex = (info, i.tolist(), got[tuple(i)], exp[tuple(i)])
    rep.add(section, group, 1, eq.size, bad, ex)
    return bad


def exp_outputs(H, rep, rng):
    """§1-2: each format x components x storage, outputs of 1-4 components of the matching kind; then
    outputs of the wrong kind (GL: undefined)."""
    n = H.W * H.H
    for dtype in DTYPES:
        for comps in (1, 2, 3, 4):
            for rb in (True, False):
                for n_out in ((4,) if QUICK and comps != 4 else (1, 2, 3, 4)):
                    kind = kind_of(dtype)
                    bits = src_bits(rng, kind, n)
                    att = H.attachment(dtype, comps, rb)
                    fbo = H.framebuffer([att])
                    fbo.clear(0.25, 0.5, 0.75, 1.0)
                    H.draw(fbo, [(0, kind, n_out)], [bits])
                    got = H.read(fbo, 0, dtype, comps)
                    exp = stored_pixels(dtype, comps, bits, n_out)
                    compare(rep, "1 output", f"{dtype} x{comps}", dtype, got, exp,
                            (dtype, comps, rb, n_out))
                    if n_out == 4 and comps == 4:
                        for rule in {"f1": ["cvtps2dq_path"], "f2": ["half_rne", "half_daz", "half_ftz_out"],
                                     "u1": ["wrap"], "u2": ["wrap"], "i1": ["wrap"], "i2": ["wrap"]}.get(dtype, []):
                            e2 = np.stack([store_channel(dtype, bits[:, c], rule) for c in range(4)], 1)
                            rep.ablate(f"{dtype}: {rule}", int((~float_bits_equal(dtype, got, e2)).sum()), e2.size)
                    if n_out < 4 and comps == 4:          # ablation: unwritten alpha as 1 (255, 1.0, 1)
                        e2 = exp.copy()
                        e2[:, 3] = {"f1": 255}.get(dtype, 1)
                        rep.ablate("unwritten output channels: alpha 1 instead of 0",
                                   int((~float_bits_equal(dtype, got, e2)).sum()), e2.size)
    # wrong kind: float outputs into integer targets, int/uint outputs into float targets, int <-> uint
    for dtype, kind in [("u1", "f"), ("i2", "f"), ("u4", "f"), ("i4", "f"), ("u2", "i"), ("i1", "u"),
                        ("f1", "i"), ("f2", "u"), ("f4", "i")]:
        bits = src_bits(rng, "f" if kind == "f" else "i", n)
        fbo = H.framebuffer([H.attachment(dtype, 4, True)])
        H.draw(fbo, [(0, kind, 4)], [bits])
        got = H.read(fbo, 0, dtype, 4)
        exp = stored_pixels(dtype, 4, bits, 4)
        compare(rep, "2 wrong kind", f"{kind} out -> {dtype}", dtype, got, exp, (dtype, kind))


def exp_mrt(H, rep, rng):
    """§3-4: several attachments of mixed formats; outputs at some locations only; colour masks per
    attachment. Each case draws twice: first every location (known content), then the case."""
    n = H.W * H.H
    ncases = 12 if QUICK else 80
    for case in range(ncases):
        k = int(rng.integers(2, 5))
        fmts = [(DTYPES[int(rng.integers(len(DTYPES)))], int(rng.integers(1, 5)), bool(rng.integers(2)))
                for _ in range(k)]
        atts = [H.attachment(d, c, rb, tag=i) for i, (d, c, rb) in enumerate(fmts)]
        fbo = H.framebuffer(atts)
        # pass 1: every location, 4 components
        outs1 = [(i, kind_of(d), 4) for i, (d, c, rb) in enumerate(fmts)]
        bits1 = [src_bits(rng, kind_of(d), n) for d, c, rb in fmts]
        H.draw(fbo, outs1, bits1)
        before = [stored_pixels(d, c, b, 4) for (d, c, rb), b in zip(fmts, bits1)]
        g1 = [H.read(fbo, i, d, c) for i, (d, c, rb) in enumerate(fmts)]
        for i, (d, c, rb) in enumerate(fmts):
            compare(rep, "3 MRT", "all locations written, mixed formats", d, g1[i], before[i], (case, fmts))
        # pass 2: a random subset of locations written (random component counts), random colour masks
        written = [i for i in range(k) if rng.random() < 0.7]
        extra = k if rng.random() < 0.3 else None            # an output beyond the last attachment
        outs2 = [(i, kind_of(fmts[i][0]), int(rng.integers(1, 5))) for i in written]
        if extra is not None:
            outs2.append((extra, "f", 4))
        masks = [tuple(bool(x) for x in rng.integers(0, 2, 4)) if rng.random() < 0.6 else (True,) * 4
                 for _ in range(k)]
        fbo.color_mask = masks
        bits2 = [src_bits(rng, kind, n) for (loc, kind, nn) in outs2]
        H.draw(fbo, outs2, bits2)
        fbo.color_mask = [(True,) * 4] * k
        for i, (d, c, rb) in enumerate(fmts):
            got = H.read(fbo, i, d, c)
            if i in written:
                j = written.index(i)
                new = stored_pixels(d, c, bits2[j], outs2[j][2])
                m = np.array(masks[i][:c])
                exp = np.where(m[None, :], new, before[i])
                grp = "location written, colour mask" if not all(masks[i]) else "location written"
            else:
                # GL: undefined. llvmpipe stores its uninitialised colour alloca (lp_state_fs.c:769): mostly 0,
                # sometimes stack garbage. Modelled as 0 (colour mask applied); counted apart, not a failure.
                m = np.array(masks[i][:c])
                exp = np.where(m[None, :], np.zeros_like(before[i]), before[i])
                eq = float_bits_equal(d, got, exp)
                rep.undefined("no output for this attachment: written as 0 (masked channels kept)",
                              int((~eq).sum()), eq.size)
                continue
            compare(rep, "3-4 MRT", grp, d, got, exp, (case, fmts, outs2, masks))


# ------------------------------------------------------------------------------------------------------
# §5 blending per format: notes/checks/blending.py holds the RGBA8 (8-bit integer) and float32 blend models;
# this file adds what make_variant_key (lp_state_fs.c:4442-4516) changes per format.
# ------------------------------------------------------------------------------------------------------
sys.path.insert(0, __import__("os").path.dirname(__import__("os").path.abspath(__file__)))
import blending as BL  # noqa: E402  (the sibling check: blend_rgba8, blend_float, factor/equation enums)


_ORIG = (BL.fadd, BL.fsub, BL.fmul)


def _tiny_before_rounding(op):
    """x86 FTZ flushes a result whose *exact* value is below 2^-126, even when it would round up to
    2^-126 (tininess is detected before rounding). blending.py's ftz() tests the rounded value; this
    wrapper (patched into blending's fadd/fsub/fmul) tests the exact float64 value (exact for one float32
    product or a sum of two float32 values)."""
    def f(a, b):
        if not BL._DAZ:
            return op(np.asarray(a, F32), np.asarray(b, F32))
        a, b = BL.ftz(a), BL.ftz(b)
        e = op(np.asarray(a, np.float64), np.asarray(b, np.float64))
        return ftz_unbounded(e)
    return f


def ftz_unbounded(e):
    """Round the (exact, or round-to-odd) float64 e to float32 under FTZ: x86 flushes when the result rounded
    to 24 bits *with unbounded exponent* is below 2^-126 (SDM vol. 1, 4.9.1.5): 0.99999994 * 2^-126 -> 0,
    but 2^-126 - 2^-252 (rounds to 2^-126) -> 2^-126."""
    e = np.asarray(e, np.float64)
    r24 = (e * 2.0**100).astype(F32).astype(np.float64) * 2.0**-100
    return np.where(np.abs(r24) < 2.0**-126, np.copysign(F32(0), e), e.astype(F32)).astype(F32)


def set_tininess(before_rounding=True):
    if before_rounding:
        BL.fadd = _tiny_before_rounding(np.add)
        BL.fsub = _tiny_before_rounding(np.subtract)
        BL.fmul = _tiny_before_rounding(np.multiply)
    else:
        BL.fadd, BL.fsub, BL.fmul = _ORIG


set_tininess(True)


def force_dst_alpha_one(f, clamped_zero):
    """lp_state_fs.c:4304-4320, applied to the RGB factors of a target without an alpha channel."""
    if f == BL.DST_ALPHA:
        return BL.ONE
    if f == BL.ONE_MINUS_DST_ALPHA:
        return BL.ZERO
    if f == BL.SRC_ALPHA_SATURATE and clamped_zero:
        return BL.ZERO
    return f


def blend_target(dtype, comps, src, dst, const, cfg, n_out=4, rule="llvmpipe"):
    """Blend for one attachment. src: (N, 4) float32 shader output (channels >= n_out are 0); dst: (N, comps)
    stored values. cfg = (rs, rd, as, ad, er, ea) as given to GL. Returns the (N, comps) stored result."""
    rs, rd, as_, ad, er, ea = cfg
    if IS_INT[dtype]:
        return None                                        # blending disabled for integer targets (l.4472-4476)
    if comps < 4 and rule != "no_alpha_fixup":             # l.4486-4506: no alpha channel in the format
        cz = dtype == "f1"                                 # unorm: SRC_ALPHA_SATURATE -> ZERO
        rs, rd = force_dst_alpha_one(rs, cz), force_dst_alpha_one(rd, cz)
        as_, ad, ea = rs, rd, er                           # alpha func and factors = the RGB ones
    src = np.array(src, F32)
    src[:, n_out:] = 0
    n = src.shape[0]
    if comps == 1 and rule != "no_one_channel_shortcuts":
        r = blend_one_channel(dtype, src, dst[:, 0], const, rs, rd, er, rule)
        if r is not None:
            return r[:, None]
    if dtype == "f1":
        d4 = np.zeros((n, 4), np.uint8)
        d4[:, 3] = 255
        d4[:, :comps] = dst
        return BL.blend_rgba8(src, d4, const, rs, rd, as_, ad, er, ea)[:, :comps]
    d4 = np.zeros((n, 4), F32)
    d4[:, 3] = 1
    d4[:, :comps] = dst.astype(F32)
    r = BL.blend_float(src, d4, const, rs, rd, as_, ad, er, ea, daz=(dtype == "f4"))[:, :comps]
    return to_half_rz(r) if dtype == "f2" else r


PIPE_FACTOR = {BL.ONE: 1, BL.SRC_COLOR: 2, BL.SRC_ALPHA: 3, BL.DST_ALPHA: 4, BL.DST_COLOR: 5,
               BL.SRC_ALPHA_SATURATE: 6, BL.CONSTANT_COLOR: 7, BL.CONSTANT_ALPHA: 8, BL.ZERO: 0x11,
               BL.ONE_MINUS_SRC_COLOR: 0x12, BL.ONE_MINUS_SRC_ALPHA: 0x13, BL.ONE_MINUS_DST_ALPHA: 0x14,
               BL.ONE_MINUS_DST_COLOR: 0x15, BL.ONE_MINUS_CONSTANT_COLOR: 0x17,
               BL.ONE_MINUS_CONSTANT_ALPHA: 0x18}


def blend_one_channel(dtype, src, d, const, rs, rd, eq, rule="llvmpipe"):
    """R8 / R16F / R32F (nr_channels == 1): lp_build_blend_aos passes not_alpha_dependent = TRUE
    (lp_bld_blend_aos.c:372-375, `|| nr_channels == 1`), so lp_build_blend's shortcuts apply
    (lp_bld_blend.c:202-244): complementary factors (pipe dst == src ^ 0x10) with ADD become a lerp, with
    SUB/RSUB (float only) an add-multiply-subtract. Returns None when no shortcut applies (equal float factors
    are handled by blending.blend_float's `same` rule)."""
    if eq in (BL.MIN, BL.MAX):
        return None
    ps, pd = PIPE_FACTOR[rs], PIPE_FACTOR[rd]
    if pd != ps ^ 0x10:
        return None
    n = src.shape[0]
    if dtype == "f1":
        if eq != BL.FUNC_ADD:
            return None
        s8 = BL.to_unorm8(src)
        d4 = np.zeros((n, 4), np.int32); d4[:, 0] = d; d4[:, 3] = 255
        c8 = np.broadcast_to(BL.to_unorm8(np.asarray(const, F32)), (n, 4))
        if ps < pd:
            w, v0, v1 = BL._factor8(rs, 0, s8, d4, c8), d.astype(np.int32), s8[:, 0]
        else:
            w, v0, v1 = BL._factor8(rd, 0, s8, d4, c8), s8[:, 0], d.astype(np.int32)
        w = np.full(n, 255) if w is None else np.asarray(w, np.int32)
        w = w + (w >> 7)                                   # [0, 255] -> [0, 256] (lp_bld_arit.c:1331)
        delta = v1 - v0
        if rule == "lerp_shift":
            r = (w * delta) >> 8
        else:                                              # pmulhrsw(w, delta << 7) & 0xff (l.1341-1346)
            r = ((w * (delta << 7) + 0x4000) >> 15) & 0xFF
        return ((v0 + r) & 0xFF).astype(np.uint8)
    daz = dtype == "f4"
    BL._DAZ = daz
    s = src.astype(F32)
    dd = d.astype(F32)
    c = np.asarray(const, F32)

    def fval(f):
        if f == BL.ZERO: return np.zeros(n, F32)
        if f == BL.ONE: return None
        if f == BL.SRC_ALPHA_SATURATE:
            return BL._minps(s[:, 3], BL.fsub(F32(1), F32(1)))     # dst alpha of an R target is 1
        b = {BL.SRC_COLOR: s[:, 0], BL.SRC_ALPHA: s[:, 3], BL.DST_COLOR: dd, BL.DST_ALPHA: np.ones(n, F32),
             BL.CONSTANT_COLOR: np.full(n, c[0], F32), BL.CONSTANT_ALPHA: np.full(n, c[3], F32)}
        return b[f] if f in b else BL.fsub(F32(1), b[f - 1])

    def mul(x, f):
        v = fval(f)
        if v is None:
            return x
        return BL.fmul(x, v)
    with np.errstate(all="ignore"):
        if eq == BL.FUNC_ADD:                              # lp_build_lerp -> lp_build_mad = llvm.fmuladd (FMA)
            f, v0, v1 = (rs, dd, s[:, 0]) if ps < pd else (rd, s[:, 0], dd)
            x = fval(f)
            x = np.ones(n, F32) if x is None else x
            delta = BL.fsub(v1, v0)
            if rule == "lerp_no_fma":
                r = BL.fadd(BL.fmul(x, delta), v0)
            else:
                e = fma32(BL.ftz(x), BL.ftz(delta), BL.ftz(v0))
                r = ftz_unbounded(e) if daz else e.astype(F32)
        else:
            t = BL.fadd(s[:, 0], dd)
            if ps < pd:
                t = mul(t, rs)
                r = BL.fsub(t, dd) if eq == BL.FUNC_SUBTRACT else BL.fsub(dd, t)
            else:
                t = mul(t, rd)
                r = BL.fsub(s[:, 0], t) if eq == BL.FUNC_SUBTRACT else BL.fsub(t, s[:, 0])
    return to_half_rz(r) if dtype == "f2" else r.astype(F32)


def fma32(a, b, c):
    """Correctly rounded float32 fma, returned as float64 rounded-to-odd (so that .astype(float32) rounds
    once, correctly): the product is exact in float64, TwoSum gives the addition's error, and an inexact sum
    with an even last bit is moved one float64 ulp toward the error."""
    p = np.asarray(a, np.float64) * np.asarray(b, np.float64)
    z = np.asarray(c, np.float64)
    s = p + z
    bb = s - p
    err = (p - (s - bb)) + (z - bb)
    fix = np.isfinite(s) & (err != 0) & ((s.view(np.uint64) & 1) == 0)
    return np.where(fix, np.nextafter(s, np.where(err > 0, np.inf, -np.inf)), s)


def nan_equal(dtype, got, exp):
    """Bit equality, except that any NaN equals any NaN (arithmetic NaN payloads are not modelled here)."""
    eq = float_bits_equal(dtype, got, exp)
    if dtype in ("f2", "f4"):
        eq |= np.isnan(got.astype(F32)) & np.isnan(exp.astype(F32))
    return eq


def exp_blend(H, rep, rng):
    """§5: blending enabled on every format (1-4 components), random factors/equations/blend colour,
    outputs of 1-4 components; integer targets with blending on; a mixed MRT with blending on."""
    gl = BL.GL(H.ctx)
    n = H.W * H.H
    fn, en = list(BL.FACTORS.values()), list(BL.EQUATIONS.values())
    per = 10 if QUICK else 40
    formats = [(d, c) for d in ("f1", "f2", "f4") for c in (1, 2, 3, 4)] + [(d, 4) for d in DTYPES if IS_INT[d]]
    for dtype, comps in formats:
        for it in range(per if not IS_INT[dtype] else 3):
            if comps == 1 and rng.random() < 0.5:          # complementary pairs: the R-format shortcuts
                fs_ = int(rng.choice(fn))
                inv = {v: k for k, v in PIPE_FACTOR.items()}
                fd_ = inv.get(PIPE_FACTOR[fs_] ^ 0x10, BL.ZERO)
                e_ = int(rng.choice([BL.FUNC_ADD, BL.FUNC_ADD, BL.FUNC_SUBTRACT, BL.FUNC_REVERSE_SUBTRACT]))
                cfg = (fs_, fd_, fs_, fd_, e_, e_) if rng.random() < 0.5 else (fd_, fs_, fd_, fs_, e_, e_)
            elif rng.random() < 0.5:
                fs_, fd_ = rng.choice(fn, 2)
                cfg = (int(fs_), int(fd_), int(fs_), int(fd_), *([int(rng.choice(en))] * 2))
            else:
                cfg = tuple(int(x) for x in rng.choice(fn, 4)) + tuple(int(x) for x in rng.choice(en, 2))
            const = BL.random_const(rng)
            n_out = 4 if rng.random() < 0.7 else int(rng.integers(1, 4))
            rb = bool(rng.integers(2))
            att = H.attachment(dtype, comps, rb)
            fbo = H.framebuffer([att])
            kind = kind_of(dtype)
            dbits = src_bits(rng, kind, n)
            if kind == "f" and rng.random() < 0.5:              # mostly moderate destination values
                dbits = BL.random_float_dst(rng, n * 4).reshape(n, 4).view(np.uint32)
            H.ctx.disable(H.mgl.BLEND)
            H.draw(fbo, [(0, kind, 4)], [dbits])
            before = stored_pixels(dtype, comps, dbits, 4)
            sb = src_bits(rng, kind, n)
            if kind == "f" and rng.random() < 0.6:
                sb = BL.random_src(rng, n * 4).reshape(n, 4).view(np.uint32)
            H.ctx.enable(H.mgl.BLEND)
            H.ctx.blend_func = cfg[:4]
            H.ctx.blend_equation = cfg[4:]
            gl.BlendColor(*[float(x) for x in const])
            H.draw(fbo, [(0, kind, n_out)], [sb])
            H.ctx.disable(H.mgl.BLEND)
            got = H.read(fbo, 0, dtype, comps)
            exp = blend_target(dtype, comps, sb.view(F32), before, const, cfg, n_out)
            if exp is None:
                exp = stored_pixels(dtype, comps, sb, n_out)
                grp = f"{dtype} x{comps}: blending on, ignored"
            else:
                grp = f"{dtype} x{comps}"
            eq = nan_equal(dtype, got, exp)
            bad = int((~eq).sum())
            ex = None
            if bad:
                i = np.argwhere(~eq)[0]
                ex = ([BL.FNAME[c] for c in cfg[:4]], [BL.ENAME[c] for c in cfg[4:]], const, n_out,
                      sb.view(F32)[i[0]], before[i[0]], got[i[0]], exp[i[0]], i[1])
            rep.add("5 blend", grp, 1, eq.size, bad, ex)
            if dtype == "f4":
                set_tininess(False)
                e2 = blend_target(dtype, comps, sb.view(F32), before, const, cfg, n_out)
                set_tininess(True)
                rep.ablate("f4: FTZ tests the rounded result (blending.py's ftz)",
                           int((~nan_equal(dtype, got, e2)).sum()), e2.size)
            if comps < 4 and not IS_INT[dtype]:
                e2 = blend_target(dtype, comps, sb.view(F32), before, const, cfg, n_out, rule="no_alpha_fixup")
                rep.ablate(f"{dtype} x1-3: no DST_ALPHA=1 fix-up (dst alpha 1, factors as given)",
                           int((~nan_equal(dtype, got, e2)).sum()), e2.size)
            if comps == 1:
                for rl in ("no_one_channel_shortcuts", "lerp_shift" if dtype == "f1" else "lerp_no_fma"):
                    e2 = blend_target(dtype, comps, sb.view(F32), before, const, cfg, n_out, rule=rl)
                    rep.ablate(f"{dtype} x1: {rl}", int((~nan_equal(dtype, got, e2)).sum()), e2.size)


# ------------------------------------------------------------------------------------------------------
# §6 clear
# ------------------------------------------------------------------------------------------------------
def to_half_rne(x):
    """_mesa_float_to_half / vcvtps2ph imm 0: round to nearest even, overflow to inf, NaN as to_half_rz."""
    x = np.asarray(x, F32)
    hb = x.astype(np.float16).view(np.uint16).copy()
    u = x.view(np.uint32)
    nan = np.isnan(x)
    hb[nan] = (((u[nan] >> 16) & 0x8000) | 0x7E00 | ((u[nan] >> 13) & 0x3FF)).astype(np.uint16)
    return hb.view(np.float16)


def clear_value(dtype, comps, color_bits, path, rule="llvmpipe"):
    """The stored value of fbo.clear(r, g, b, a): color_bits = the float32 bits of the clear colour, as GL
    keeps it (glClearColor stores floats unclamped; an integer buffer reads the same union as ints).
    path 'pack' (a full clear): pipe->clear -> util_pack_color_union -> util_format_pack_rgba: f1
    float -> unorm (clamp, NaN -> 0, round), f2 _mesa_float_to_float16_rtz (u_format_pack.py:428: vcvtps2ph
    imm 3, toward zero), f4 bits, integers pack_rgba_uint/sint from the union's ints (clamped);
    path 'quad' (scissor or partial mask): clear_with_quad draws the colour, the §1 store.
    Both give the §1 rule for every format."""
    cb = np.asarray(color_bits, np.uint32)[None, :]
    if dtype == "f2" and rule == "half_rne":
        return np.stack([to_half_rne(cb[:, c].view(F32)) for c in range(comps)], 1)
    return stored_pixels(dtype, comps, cb, 4)


def random_clear_colour(rng, kind):
    b = random_float_bits(rng, 4) if kind == "f" or rng.random() < 0.5 else random_int_bits(rng, 4)
    b = b.copy()
    nan = (b & 0x7F800000) == 0x7F800000
    nan &= (b & 0x7FFFFF) != 0
    b[nan] |= 0x00400000            # moderngl's "f" argument goes through a double: signalling NaNs quieten
    return b


def exp_clear(H, rep, rng):
    """§6: fbo.clear on every format; full, with viewport= (scissor), with a partial colour mask; MRT."""
    reps = 4 if QUICK else 16
    for dtype in DTYPES:
        for comps in (1, 2, 3, 4):
            for it in range(reps):
                rb = bool(rng.integers(2))
                fbo = H.framebuffer([H.attachment(dtype, comps, rb)])
                kind = kind_of(dtype)
                b0 = src_bits(rng, kind, H.W * H.H)
                H.draw(fbo, [(0, kind, 4)], [b0])
                before = stored_pixels(dtype, comps, b0, 4)
                cb = random_clear_colour(rng, kind)
                mode = ["full", "viewport", "mask"][it % 3]
                vp = None
                mask = (True,) * 4
                if mode == "viewport":
                    x0, y0 = int(rng.integers(0, H.W - 1)), int(rng.integers(0, H.H - 1))
                    vp = (x0, y0, int(rng.integers(1, H.W - x0 + 1)), int(rng.integers(1, H.H - y0 + 1)))
                if mode == "mask":
                    while all(mask[:comps]):
                        mask = tuple(bool(v) for v in rng.integers(0, 2, 4))
                fbo.color_mask = mask
                fbo.clear(*[float(v) for v in cb.view(F32)], viewport=vp)
                fbo.color_mask = (True,) * 4
                got = H.read(fbo, 0, dtype, comps).reshape(H.H, H.W, comps)
                full_vp = vp is not None and vp == (0, 0, H.W, H.H)
                path = "pack" if (mode == "full" or full_vp) else "quad"
                val = clear_value(dtype, comps, cb, path)
                exp = np.broadcast_to(val, (H.H * H.W, comps)).reshape(H.H, H.W, comps).copy()
                m = np.array(mask[:comps])
                exp = np.where(m, exp, before.reshape(H.H, H.W, comps))
                if vp is not None:
                    yy, xx = np.mgrid[0:H.H, 0:H.W]
                    inside = (xx >= vp[0]) & (xx < vp[0] + vp[2]) & (yy >= vp[1]) & (yy < vp[1] + vp[3])
                    exp = np.where(inside[..., None], exp, before.reshape(H.H, H.W, comps))
                compare(rep, "6 clear", f"{dtype}: {'full' if path == 'pack' else mode + ' (quad)'}", dtype,
                        got, exp, (dtype, comps, rb, mode, vp, mask, cb.view(F32)))
                if dtype == "f2" and vp is None:
                    other = clear_value(dtype, comps, cb, path, rule="half_rne")
                    e2 = np.where(m, np.broadcast_to(other, exp.shape), exp)
                    rep.ablate("f2 clear: round to nearest even (glClearColor to half)",
                               int((~float_bits_equal(dtype, got, e2)).sum()), e2.size)
    # MRT: one clear colour, attachments of mixed formats
    for it in range(4 if QUICK else 20):
        k = int(rng.integers(2, 5))
        fmts = [(DTYPES[int(rng.integers(len(DTYPES)))], int(rng.integers(1, 5)), bool(rng.integers(2))) for _ in range(k)]
        fbo = H.framebuffer([H.attachment(d, c, rb, tag=i) for i, (d, c, rb) in enumerate(fmts)])
        cb = random_clear_colour(rng, "f")
        fbo.clear(*[float(v) for v in cb.view(F32)])
        for i, (d, c, rb) in enumerate(fmts):
            got = H.read(fbo, i, d, c)
            exp = np.broadcast_to(clear_value(d, c, cb, "pack"), got.shape)
            compare(rep, "6 clear", "MRT full clear, mixed formats", d, got, exp, (fmts, cb.view(F32)))


# ------------------------------------------------------------------------------------------------------
# §7 fbo.read conversions (glReadPixels)
# ------------------------------------------------------------------------------------------------------
INT_RANGE = {"u1": (0, 255), "u2": (0, 65535), "u4": (0, 2**32 - 1), "i1": (-128, 127),
             "i2": (-32768, 32767), "i4": (-2**31, 2**31 - 1)}


def read_model(sd, stored, rd, rc, clamp=False, rule="llvmpipe"):
    """stored: (N, sc) values of format sd; returns the (N, rc) values fbo.read(components=rc, dtype=rd)
    gives, or None where GL raises GL_INVALID_OPERATION (integer <-> non-integer)."""
    if IS_INT[sd] != IS_INT[rd]:
        return None
    n, sc = stored.shape
    if sd == rd and not clamp and rule != "always_convert":   # same dtype: channels copied (sNaNs kept),
        out = np.zeros((n, 4), NP[rd])              # missing ones (0, 0, 1)
        out[:, 3] = {"f1": 255, "f2": 1.0, "f4": 1.0}.get(rd, 1)
        out[:, :sc] = stored
        return out[:, :rc]
    if not IS_INT[sd]:
        if sd == "f1":
            v = stored.astype(F32) * (F32(1) / F32(255)) if rule != "div255" else stored.astype(F32) / F32(255)
        elif sd == "f2":
            v = stored.astype(F32)
            u = v.view(np.uint32)
            v = np.where(np.isnan(v), (u | 0x00400000).view(F32), v)      # vcvtph2ps quietens NaNs
        else:
            v = stored.astype(F32)
        full = np.zeros((n, 4), F32)
        full[:, 3] = 1
        full[:, :sc] = v
        if clamp:
            full = np.where(full > 0, full, F32(0))
            full = np.where(full < 1, full, F32(1)).astype(F32)
        full = full[:, :rc]
        if rd == "f1":
            return to_unorm8(full)
        if rd == "f2":
            return full.astype(np.float16) if rule == "half_numpy" else (
                to_half_rz(full) if rule == "half_rz" else to_half_rne(full))
        return full
    full = np.zeros((n, 4), np.int64)
    full[:, 3] = 1
    full[:, :sc] = stored.astype(np.int64)
    full = full[:, :rc]
    if rule == "int_wrap":
        return full.astype(NP[rd])
    lo, hi = INT_RANGE[rd]
    return np.clip(full, lo, hi).astype(NP[rd])


def random_stored(rng, dtype, n, comps):
    if dtype == "f1":
        return rng.integers(0, 256, (n, comps)).astype(np.uint8)
    if dtype == "f2":
        return rng.integers(0, 65536, (n, comps)).astype(np.uint16).view(np.float16)
    if dtype == "f4":
        return random_float_bits(rng, n * comps).reshape(n, comps).view(F32)
    return store_channel(dtype, random_int_bits(rng, n * comps)).reshape(n, comps)


def exp_read(H, rep, rng):
    """§7: every stored format (1-4 components) read with every dtype and 1-4 components, clamp on/off,
    alignment 1/2/4/8, a sub-rectangle viewport, read_into."""
    n = H.W * H.H
    for sd in DTYPES:
        for sc in (1, 2, 3, 4):
            tex = H.attachment(sd, sc, False)
            fbo = H.framebuffer([tex])
            stored = random_stored(rng, sd, n, sc)
            if sd == "f1":
                stored[: min(n, 256), 0] = np.arange(min(n, 256))
            tex.write(np.ascontiguousarray(stored).tobytes())
            for rd in DTYPES:
                for rc in ((4,) if QUICK and sc != 4 else (1, 2, 3, 4)):
                    clamp = (not IS_INT[sd]) and rng.random() < 0.25
                    H.ctx.error
                    raw = fbo.read(components=rc, dtype=rd, clamp=clamp)
                    err = H.ctx.error
                    exp = read_model(sd, stored, rd, rc, clamp)
                    if exp is None:
                        rep.add("7 read", "integer <-> non-integer: GL_INVALID_OPERATION, bytes uninitialised",
                                1, 1, int(err != "GL_INVALID_OPERATION"), (sd, rd, err))
                        continue
                    got = np.frombuffer(raw, NP[rd]).reshape(n, rc)
                    grp = f"{sd} read as {rd}" + (" (clamp=True)" if clamp else "")
                    compare(rep, "7 read", grp, rd, got, exp, (sd, sc, rd, rc, clamp))
                    for rule in {("f1", "f4"): ["div255"], ("f4", "f2"): ["half_rz"], ("f2", "f2"): ["always_convert"],
                                 ("i4", "u2"): ["int_wrap"], ("u4", "i4"): ["int_wrap"],
                                 ("i2", "u1"): ["int_wrap"]}.get((sd, rd), []):
                        e2 = read_model(sd, stored, rd, rc, clamp, rule)
                        rep.ablate(f"read {sd} as {rd}: {rule}", int((~float_bits_equal(rd, got, e2)).sum()), e2.size)
            # viewport, alignment, read_into
            for it in range(2):
                x0, y0 = int(rng.integers(0, H.W - 1)), int(rng.integers(0, H.H - 1))
                vp = (x0, y0, int(rng.integers(1, H.W - x0 + 1)), int(rng.integers(1, H.H - y0 + 1)))
                rd = sd
                rc = int(rng.integers(1, 5))
                al = int(rng.choice([1, 2, 4, 8]))
                if it == 0:
                    raw = fbo.read(viewport=vp, components=rc, dtype=rd, alignment=al)
                else:
                    buf = bytearray(len(fbo.read(viewport=vp, components=rc, dtype=rd, alignment=al)) + 16)
                    fbo.read_into(buf, viewport=vp, components=rc, dtype=rd, alignment=al, write_offset=16)
                    raw = bytes(buf[16:])
                esz = np.dtype(NP[rd]).itemsize
                row = vp[2] * rc * esz
                pitch = (row + al - 1) // al * al
                assert len(raw) == pitch * vp[3], (len(raw), pitch, vp)
                got = np.stack([np.frombuffer(raw[y * pitch: y * pitch + row], NP[rd]) for y in range(vp[3])])
                full = read_model(sd, stored, rd, rc).reshape(H.H, H.W, rc)
                exp = full[vp[1]:vp[1] + vp[3], vp[0]:vp[0] + vp[2]].reshape(vp[3], -1)
                compare(rep, "7 read", "viewport + alignment (read / read_into)", rd, got, exp, (sd, sc, vp, rc, al))


# ------------------------------------------------------------------------------------------------------
# §8 ctx.copy_framebuffer
# ------------------------------------------------------------------------------------------------------
def blit_model(sd, stored, dd, dc, rule="llvmpipe"):
    """glBlitFramebuffer(COLOR, NEAREST), same-size rectangles. stored: (N, sc). Returns (N, dc) or None when GL
    refuses (integer <-> non-integer, signed <-> unsigned integer: GL_INVALID_OPERATION, nothing copied)."""
    if IS_INT[sd] != IS_INT[dd] or (IS_INT[sd] and sd[0] != dd[0]):
        return None
    n, sc = stored.shape
    if sd == dd and (sc == dc or (sc, dc) == (4, 3)) and rule != "always_shader":
        return stored[:, :dc].copy()  # a copy (util_try_blit_via_copy_region; RGB is stored as RGBX), sNaNs kept
    if IS_INT[sd]:
        full = np.zeros((n, 4), np.int64)
        full[:, 3] = 1
        full[:, :sc] = stored.astype(np.int64)
        bits = (full & 0xFFFFFFFF).astype(np.uint32)        # the blit shader's integer texel -> §1 store
        return stored_pixels(dd, dc, bits, 4)
    if sd == "f1":
        v = stored.astype(F32) * (F32(1) / F32(255)) if rule != "div255" else stored.astype(F32) / F32(255)
    else:
        v = stored.astype(F32)
        if sd == "f2":                                       # vcvtph2ps quietens NaNs
            v = np.where(np.isnan(v), (v.view(np.uint32) | 0x00400000).view(F32), v)
    full = np.zeros((n, 4), F32)
    full[:, 3] = 1
    full[:, :sc] = v
    return stored_pixels(dd, dc, full.view(np.uint32), 4)


def exp_copy(H, rep, rng):
    """§8: copy_framebuffer between one-attachment framebuffers of every format pair (random components),
    different sizes, MRT, and into a texture (glCopyTexImage2D)."""
    import moderngl
    n = H.W * H.H
    pairs = [(a, b) for a in DTYPES for b in DTYPES] + [("f2", "f2")] * 12
    if QUICK:
        pairs = [pairs[i] for i in rng.choice(len(pairs), 30, replace=False)]
    for sd, dd in pairs:
        sc, dc = int(rng.integers(1, 5)), int(rng.integers(1, 5))
        st = H.attachment(sd, sc, bool(rng.integers(2)), tag=10)
        dt = H.attachment(dd, dc, bool(rng.integers(2)), tag=11)
        sf, df = H.framebuffer([st]), H.framebuffer([dt])
        stored = random_stored(rng, sd, n, sc)
        ks, kd = kind_of(sd), kind_of(dd)
        if isinstance(st, moderngl.Texture):
            st.write(np.ascontiguousarray(stored).tobytes())
        else:
            b = src_bits(rng, ks, n); H.draw(sf, [(0, ks, 4)], [b]); stored = stored_pixels(sd, sc, b, 4)
        db = src_bits(rng, kd, n); H.draw(df, [(0, kd, 4)], [db]); before = stored_pixels(dd, dc, db, 4)
        H.ctx.error
        H.ctx.copy_framebuffer(df, sf)
        err = H.ctx.error
        got = H.read(df, 0, dd, dc)
        exp = blit_model(sd, stored, dd, dc)
        if exp is None:
            rep.add("8 copy", "integer <-> float or signed <-> unsigned: GL_INVALID_OPERATION, dst unchanged", 1,
                    got.size, int((~float_bits_equal(dd, got, before)).sum()) + int(err != "GL_INVALID_OPERATION"),
                    (sd, dd, err))
            continue
        compare(rep, "8 copy", f"{sd} -> {dd}" if sd == dd else f"{'float' if not IS_INT[sd] else 'int'} -> other",
                dd, got, exp, (sd, sc, dd, dc))
        if sd == dd == "f2" and (sc == dc or (sc, dc) == (4, 3)):
            e2 = blit_model(sd, stored, dd, dc, rule="always_shader")
            rep.ablate("copy f2 -> f2 (same components) through the shader (NaNs quietened)",
                       int((~float_bits_equal(dd, got, e2)).sum()), e2.size)
        if sd == "f1" and dd in ("f4", "f2"):
            e2 = blit_model(sd, stored, dd, dc, rule="div255")
            rep.ablate("copy f1 -> f2/f4: k / 255 instead of k * (1/255)", int((~float_bits_equal(dd, got, e2)).sum()), e2.size)
    # different sizes: the common lower-left rectangle
    for it in range(3 if QUICK else 8):
        d = ["f1", "f4", "u2", "i4", "f2"][it % 5]
        c = int(rng.integers(1, 5))
        w1, h1, w2, h2 = [int(x) for x in rng.integers(5, 40, 4)]
        a = H.ctx.texture((w1, h1), c, dtype=d); b = H.ctx.texture((w2, h2), c, dtype=d)
        s1 = random_stored(rng, d, w1 * h1, c); s2 = random_stored(rng, d, w2 * h2, c)
        a.write(s1.tobytes()); b.write(s2.tobytes())
        H.ctx.copy_framebuffer(H.ctx.framebuffer([b]), H.ctx.framebuffer([a]))
        got = np.frombuffer(b.read(), NP[d]).reshape(h2, w2, c)
        exp = s2.reshape(h2, w2, c).copy()
        w, h = min(w1, w2), min(h1, h2)
        exp[:h, :w] = s1.reshape(h1, w1, c)[:h, :w]
        compare(rep, "8 copy", "different sizes: lower-left min(w) x min(h) copied", d, got, exp, (d, c, w1, h1, w2, h2))
    # MRT: attachment i -> attachment i
    fm = [("f1", 4), ("f4", 2), ("u1", 3)]
    srcs = [H.attachment(d, c, False, tag=20 + i) for i, (d, c) in enumerate(fm)]
    dsts = [H.attachment(d, c, True, tag=30 + i) for i, (d, c) in enumerate(fm)]
    data = []
    for t, (d, c) in zip(srcs, fm):
        v = random_stored(rng, d, n, c); t.write(v.tobytes()); data.append(v)
    dfb = H.framebuffer(dsts)
    H.ctx.copy_framebuffer(dfb, H.framebuffer(srcs))
    for i, (d, c) in enumerate(fm):
        compare(rep, "8 copy", "MRT: each attachment to the same index", d, H.read(dfb, i, d, c), data[i], (i, d))
    try:
        H.ctx.copy_framebuffer(H.framebuffer(dsts[:2]), H.framebuffer(srcs))
        rep.add("8 copy", "different attachment counts raise moderngl.Error", 1, 1, 1)
    except moderngl.Error:
        rep.add("8 copy", "different attachment counts raise moderngl.Error", 1, 1, 0)
    # texture destination: glCopyTexImage2D(GL_TEXTURE_2D, 0, unsized RED/RG/RGB/RGBA, ...)
    for d in ("f1", "f4", "f2"):
        st = H.attachment(d, 4, False, tag=40)
        v = random_stored(rng, "f1", n, 4) if d == "f1" else (rng.random((n, 4)) * 1.2 - 0.1).astype(NP[d])
        st.write(np.ascontiguousarray(v).tobytes())
        dst = H.ctx.texture((H.W, H.H), 4, dtype=d)
        H.ctx.error
        H.ctx.copy_framebuffer(dst, H.framebuffer([st]))
        err = H.ctx.error
        got = np.frombuffer(dst.read(), NP[d]).reshape(n, 4)
        # the unsized GL_RGBA re-specifies the texture as RGBA8: the float data is quantised to 8 bits
        q = to_unorm8(v.astype(F32)) if d != "f1" else v
        exp = read_model("f1", q, d, 4) if d != "f1" else q
        compare(rep, "8 copy", f"into a texture ({d}): becomes GL_RGBA (8-bit)", d, got, exp, (d, err))


def print_report(rep, t0):
    print("\n| section | group | configs | values | mismatches |\n|---|---|---:|---:|---:|")
    for s, g, c, v, b in rep.rows:
        print(f"| {s} | {g} | {c} | {v:,} | {b:,} |")
    for k, v in rep.first.items():
        print("  first mismatch", k, v)
    if rep.undef:
        print("\n| GL-undefined case (not modelled; not a failure) | values differing from the guess | of |"
              "\n|---|---:|---:|")
        for a, (b, t) in rep.undef.items():
            print(f"| {a} | {b:,} | {t:,} |")
    print("\n| ablation | mismatches | of |\n|---|---:|---:|")
    for a, (b, t) in rep.abl.items():
        print(f"| {a} | {b:,} | {t:,} |")
    print(f"\n{time.time() - t0:.1f} s")


def main():
    t0 = time.time()
    H = Harness((32, 16) if QUICK else (64, 64))
    seeds = [int(a.split("=")[1]) for a in sys.argv if a.startswith("--seed=")]
    rng = np.random.default_rng(seeds[0] if seeds else 20261214)
    rep = Report()
    only = [a.split("=")[1] for a in sys.argv if a.startswith("--only=")]
    for name, fn in EXPERIMENTS:
        if not only or name in only:
            fn(H, rep, rng)
    print_report(rep, t0)
    return sum(r[4] for r in rep.rows)


EXPERIMENTS = [("outputs", exp_outputs), ("mrt", exp_mrt), ("blend", exp_blend), ("clear", exp_clear), ("read", exp_read), ("copy", exp_copy)]

if __name__ == "__main__":
    sys.exit(1 if main() else 0)
