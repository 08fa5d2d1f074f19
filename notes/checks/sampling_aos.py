"""Model of Mesa 22.3.6 llvmpipe's 8-bit AoS texture sampling path (2D, normalized
coordinates, NEAREST / LINEAR, REPEAT / CLAMP_TO_EDGE), checked bit-exactly
against llvmpipe.

Standalone: numpy + moderngl only.  Running it renders every configuration on
llvmpipe (headless EGL, software) and prints the agreement table.

    python sampling_aos.py            # full table (>= 10,240 coords per config)
    python sampling_aos.py --quick    # fewer configurations

Source: src/gallium/auxiliary/gallivm/lp_bld_sample_aos.c (mesa-22.3.6-1+deb12u1),
see notes/llvmpipe-sampling-aos.md for the citations.
"""
from __future__ import annotations

import os
import sys

import numpy as np

F32 = np.float32
INT_MIN = np.int32(-2**31)
RCP255 = F32(1.0 / 255.0)          # 0x3B808081, the lp_build_unsigned_norm_to_float scale
FRACT_MAX = F32(1.0 - 2.0**-24)    # 0x3F7FFFFF, clamp_fract() in lp_bld_arit.c


# --------------------------------------------------------------------------
# x86 conversions as llvmpipe emits them
# --------------------------------------------------------------------------
def cvtps2dq(x):
    """float32 -> int32, round to nearest even (MXCSR); NaN / |x| >= 2^31 -> INT_MIN."""
    x = np.asarray(x, F32)
    ok = np.isfinite(x) & (x >= F32(-2.0**31)) & (x < F32(2.0**31))
    r = np.where(ok, np.rint(np.where(ok, x, 0)), 0).astype(np.int64)
    return np.where(ok, r, -2**31).astype(np.int32)


def cvttps2dq(x):
    """float32 -> int32, truncation (fptosi); NaN / out of range -> INT_MIN."""
    x = np.asarray(x, F32)
    ok = np.isfinite(x) & (x >= F32(-2.0**31)) & (x < F32(2.0**31))
    r = np.where(ok, np.trunc(np.where(ok, x, 0)), 0).astype(np.int64)
    return np.where(ok, r, -2**31).astype(np.int32)


def i32(x):
    """wrap an int64 array to int32 (LLVM add/sub wrap)."""
    return ((np.asarray(x, np.int64) + 2**31) % 2**32 - 2**31).astype(np.int32)


def ftz(x):
    """llvmpipe runs shaders with MXCSR DAZ|FTZ (denormals are zero): denormal
    operands and results of float ops become +-0."""
    x = np.asarray(x, F32)
    return np.where(np.abs(x) < F32(2.0**-126), np.copysign(F32(0), x), x).astype(F32)


def fmul(a, b):
    return ftz(ftz(a) * ftz(b))


def fsub(a, b):
    return ftz(ftz(a) - ftz(b))


def is_pot(n):
    return n > 0 and (n & (n - 1)) == 0


# --------------------------------------------------------------------------
# coordinate wrapping (one axis)
# --------------------------------------------------------------------------
def nearest_index(s, size, wrap, pot):
    """lp_build_sample_image_nearest + lp_build_sample_wrap_nearest_int."""
    s = np.asarray(s, F32)
    sc = fmul(s, F32(size))                            # lp_build_unnormalized_coords
    i = cvttps2dq(np.floor(sc))                        # lp_build_ifloor: llvm.floor + fptosi
    if wrap == "repeat":
        if pot:
            return (i & np.int32(size - 1)).astype(np.int64)
        f = fsub(s, np.floor(ftz(s)))                  # lp_build_fract
        f = np.where(np.isnan(f), FRACT_MAX, np.minimum(f, FRACT_MAX)).astype(F32)  # clamp_fract
        return cvttps2dq(fmul(f, F32(size))).astype(np.int64)  # itrunc
    # clamp to edge
    return np.clip(i.astype(np.int64), 0, size - 1)


def linear_index(s, size, wrap, pot):
    """lp_build_sample_image_linear + lp_build_sample_wrap_linear_int
    (+ lp_build_coord_repeat_npot_linear_int).  Returns i0, i1, weight (0..255)."""
    s = np.asarray(s, F32)
    if wrap == "repeat" and not pot:
        f = fsub(s, np.floor(ftz(s)))                  # lp_build_fract (NOT the safe one)
        f = fmul(f, F32(size))
        f = fmul(f, F32(256))
        u = i32(cvtps2dq(f).astype(np.int64) - 128)
        w = (u & 255).astype(np.int64)
        i0 = (u >> 8).astype(np.int64)
        i0 = np.where(i0 < 0, size - 1, i0)
        i0 = np.minimum(i0, size - 1)
        i1 = np.where(i0 != size - 1, i0 + 1, 0)
        return i0, i1, w
    sc = fmul(s, F32(size * 256))                      # int_size << 8, to float, s * that
    u = i32(cvtps2dq(sc).astype(np.int64) - 128)       # lp_build_iround, add -128
    w = (u & 255).astype(np.int64)
    i0 = (u >> 8).astype(np.int64)                     # ashr 8
    if wrap == "repeat":                               # pot
        i0 = i0 & (size - 1)
        i1 = np.where(i0 != size - 1, i0 + 1, 0)
        return i0, i1, w
    lmask = i0 >= 0
    umask = i0 < size - 1
    c0 = np.where(lmask, i0, 0)
    c0 = np.where(umask, c0, size - 1)
    i1 = np.where(lmask & umask, c0 + 1, c0)
    return c0, i1, w


def lerp8(w, v0, v1):
    """lp_build_lerp_simple, 8.8 fixed point, PRESCALED weights (pmulhrsw):
    v0 + ((w * ((v1 - v0) << 7) + 0x4000) >> 15), low 8 bits, 8-bit add."""
    d = v1.astype(np.int64) - v0.astype(np.int64)
    t = (w * (d * 128) + 0x4000) >> 15
    return ((v0.astype(np.int64) + (t & 0xFF)) & 0xFF)


# --------------------------------------------------------------------------
# whole sample
# --------------------------------------------------------------------------
def texel_bytes(data, components):
    """bytes -> H x W x 4 RGBA8 as the AoS fetch delivers them (missing channels
    filled with 0, 0, 255; RGBX's X read as 255 by the format swizzle later)."""
    h, w = data.shape[:2]
    out = np.zeros((h, w, 4), np.int64)
    out[..., 3] = 255
    out[..., :components] = data[..., :components]
    return out


def sample_bytes(img, s, t, filt, wrap_s, wrap_t, pot_w=None, pot_h=None):
    """One mip level, 8-bit result (N x 4 ints).  pot_w/pot_h: whether the BASE
    level (width0/height0) is a power of two -- that, not the level's own size,
    picks the pot or npot REPEAT code (lp_sampler_static_texture_state)."""
    H, W = img.shape[:2]
    pot_w = is_pot(W) if pot_w is None else pot_w
    pot_h = is_pot(H) if pot_h is None else pot_h
    if filt == "nearest":
        x = nearest_index(s, W, wrap_s, pot_w)
        y = nearest_index(t, H, wrap_t, pot_h)
        return img[y, x]
    x0, x1, ws = linear_index(s, W, wrap_s, pot_w)
    y0, y1, wt = linear_index(t, H, wrap_t, pot_h)
    ws = ws[:, None]
    wt = wt[:, None]
    r0 = lerp8(ws, img[y0, x0], img[y0, x1])          # x first, on both rows
    r1 = lerp8(ws, img[y1, x0], img[y1, x1])
    return lerp8(wt, r0, r1)                          # then y


def sample_aos(img, s, t, filt, wrap_s, wrap_t, swizzle="RGBA"):
    """img: H x W x 4 int bytes (after texel_bytes). s, t float32 arrays.
    Returns N x 4 float32 as the shader sees them."""
    c = sample_bytes(img, s, t, filt, wrap_s, wrap_t)
    rgba = (c.astype(F32) * RCP255).astype(F32)        # sitofp, fmul 1/255
    out = np.empty_like(rgba)
    for k, ch in enumerate(swizzle.upper()):           # apply_sampler_swizzle
        if ch in "RGBA":
            out[:, k] = rgba[:, "RGBA".index(ch)]
        else:
            out[:, k] = F32(0.0) if ch == "0" else F32(1.0)
    return out


def sample_aos_trilinear(levels, s, t, lod, filt, wrap_s, wrap_t):
    """Mip filter LINEAR with explicit per-pixel lod (textureLod), lod in
    [0, nlevels-1]: weight = fptosi(fract(lod) * 256) (truncation), lerp8 of the
    two levels' 8-bit results (lp_build_sample_mipmap)."""
    lod = np.asarray(lod, F32)
    lv0 = np.floor(lod).astype(np.int64)
    fp = fsub(lod, np.floor(lod))
    wl = cvttps2dq(fmul(fp, F32(256))).astype(np.int64)[:, None]
    nlev = len(levels)
    H0, W0 = levels[0].shape[:2]
    res = np.zeros((len(s), 4), np.int64)
    for L in range(nlev):
        sel = lv0 == L
        if not sel.any():
            continue
        def one(level):
            return sample_bytes(levels[level], s[sel], t[sel], filt, wrap_s, wrap_t,
                                is_pot(W0), is_pot(H0))
        c0 = one(L)
        if L + 1 < nlev:
            c1 = one(L + 1)
            c0 = lerp8(wl[sel], c0, c1)
        res[sel] = c0
    return (res.astype(F32) * RCP255).astype(F32)


# --------------------------------------------------------------------------
# llvmpipe side
# --------------------------------------------------------------------------
_ctx = None
GRID = (128, 80)   # 10,240 coordinates per configuration


def context():
    global _ctx
    if _ctx is None:
        os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
        os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
        import moderngl
        _ctx = moderngl.create_context(standalone=True, backend="egl")
        assert "llvmpipe" in _ctx.info["GL_RENDERER"], _ctx.info["GL_RENDERER"]
    return _ctx


VS = """#version 330
in vec2 pos; void main() { gl_Position = vec4(pos, 0.0, 1.0); }"""
FS = """#version 330
uniform sampler2D coords;
uniform sampler2D tex;
out vec4 color;
void main() {
    vec4 c = texelFetch(coords, ivec2(gl_FragCoord.xy), 0);
    color = %s;
}"""

_progs = {}


def render(tex, st, lod=None):
    """Sample `tex` at the (s, t) pairs (N x 2 float32, N == GRID[0]*GRID[1])."""
    import moderngl
    ctx = context()
    key = "lod" if lod is not None else "tex"
    if key not in _progs:
        expr = "textureLod(tex, c.xy, c.z)" if lod is not None else "texture(tex, c.xy)"
        prog = ctx.program(vertex_shader=VS, fragment_shader=FS % expr)
        quad = np.array([-1, -1, 1, -1, -1, 1, 1, 1], F32)
        vbo = ctx.buffer(quad.tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "2f", "pos")])
        _progs[key] = (prog, vao, vbo)
    prog, vao, _ = _progs[key]
    w, h = GRID
    cd = np.zeros((h * w, 4), F32)
    cd[:, :2] = st
    if lod is not None:
        cd[:, 2] = lod
    ctex = ctx.texture((w, h), 4, cd.tobytes(), dtype="f4")
    ctex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = ctx.texture((w, h), 4, dtype="f4")
    fbo = ctx.framebuffer([out])
    fbo.use()
    ctx.viewport = (0, 0, w, h)
    ctex.use(0)
    tex.use(1)
    prog["coords"].value = 0
    prog["tex"].value = 1
    vao.render(moderngl.TRIANGLE_STRIP)
    res = np.frombuffer(fbo.read(components=4, dtype="f4"), F32).reshape(-1, 4).copy()
    fbo.release(); out.release(); ctex.release()
    return res


# --------------------------------------------------------------------------
# test coordinates
# --------------------------------------------------------------------------
def make_coords(rng, W, H, n):
    specials = np.array([np.nan, -np.nan, np.inf, -np.inf, 1e30, -1e30, 3e9, -3e9,
                         1e9, -1e9, 2.0**24, -(2.0**24), 0.0, -0.0, 1e-10, -1e-10,
                         1e-40, -1e-40, 1.0, -1.0, 0.5, 1.0 - 2**-24, -(2**-24),
                         2.0, -2.0, 3.0, 1e5, -1e5, 65537.3, -65537.3], F32)
    vals = []
    # uniform in [-3, 3]
    vals.append(rng.uniform(-3, 3, n).astype(F32))
    # exact texel centres / edges and rounding ties of s*W*256 (k + 0.5) / (256 W)
    for size in (W, H):
        k = rng.integers(-3 * 256 * size, 3 * 256 * size, n // 4)
        vals.append(((k + 0.5) / (256.0 * size)).astype(F32))
        k = rng.integers(-3 * 2 * size, 3 * 2 * size, n // 8)
        vals.append((k / (2.0 * size)).astype(F32))
    # neighbours of those (one ulp either way)
    base = np.concatenate(vals[1:])
    vals.append(np.nextafter(base, F32(np.inf)).astype(F32))
    vals.append(np.nextafter(base, F32(-np.inf)).astype(F32))
    pool = np.concatenate(vals)
    s = rng.choice(pool, n).astype(F32)
    t = rng.choice(pool, n).astype(F32)
    # pure uniform pairs on the first third, specials sprinkled on the last part
    s[: n // 3] = rng.uniform(-3, 3, n // 3).astype(F32)
    t[: n // 3] = rng.uniform(-3, 3, n // 3).astype(F32)
    m = 2 * len(specials) ** 2
    ss, tt = np.meshgrid(specials, specials)
    s[n - len(ss.ravel()):] = ss.ravel()
    t[n - len(tt.ravel()):] = tt.ravel()
    idx = rng.integers(n // 3, n - len(ss.ravel()), m)
    s[idx[: m // 2]] = rng.choice(specials, m // 2)
    t[idx[m // 2:]] = rng.choice(specials, m - m // 2)
    return np.stack([s, t], 1)


def bits_mismatch(a, b):
    return np.any(a.view(np.uint32) != b.view(np.uint32), axis=1)


def run_config(rng, W, H, comps, filt, wrap, swizzle="RGBA", verbose=False):
    import moderngl
    ctx = context()
    data = rng.integers(0, 256, (H, W, comps), dtype=np.uint8)
    tex = ctx.texture((W, H), comps, data.tobytes(), dtype="f1", alignment=1)
    f = moderngl.NEAREST if filt == "nearest" else moderngl.LINEAR
    tex.filter = (f, f)
    tex.repeat_x = tex.repeat_y = (wrap == "repeat")
    if swizzle != "RGBA":
        tex.swizzle = swizzle
    n = GRID[0] * GRID[1]
    st = make_coords(rng, W, H, n)
    got = render(tex, st)
    tex.release()
    want = sample_aos(texel_bytes(data, comps), st[:, 0], st[:, 1], filt, wrap, wrap, swizzle)
    bad = bits_mismatch(got, want)
    if verbose and bad.any():
        for i in np.nonzero(bad)[0][:8]:
            print("   s=%r t=%r got=%s want=%s" % (st[i, 0], st[i, 1], got[i], want[i]))
    return n, int(bad.sum())


def run_trilinear(rng, W, H, comps, filt, wrap, verbose=False):
    """LINEAR_MIPMAP_LINEAR / NEAREST_MIPMAP_LINEAR via textureLod with lod in [0, L-1]
    (min == mag filter, so AoS); mip levels read back from llvmpipe."""
    import moderngl
    ctx = context()
    data = rng.integers(0, 256, (H, W, comps), dtype=np.uint8)
    tex = ctx.texture((W, H), comps, data.tobytes(), dtype="f1", alignment=1)
    tex.build_mipmaps()
    nlev = 1 + int(np.floor(np.log2(max(W, H))))
    levels = []
    for L in range(nlev):
        w, h = max(W >> L, 1), max(H >> L, 1)
        b = np.frombuffer(tex.read(level=L, alignment=1), np.uint8).reshape(h, w, comps)
        levels.append(texel_bytes(b, comps))
    mf = {"nearest": moderngl.NEAREST_MIPMAP_LINEAR, "linear": moderngl.LINEAR_MIPMAP_LINEAR}[filt]
    mag = moderngl.NEAREST if filt == "nearest" else moderngl.LINEAR
    tex.filter = (mf, mag)
    tex.repeat_x = tex.repeat_y = (wrap == "repeat")
    n = GRID[0] * GRID[1]
    st = rng.uniform(-3, 3, (n, 2)).astype(F32)
    lod = rng.uniform(0, nlev - 1, n).astype(F32)
    lod[: n // 8] = (rng.integers(0, 256 * (nlev - 1), n // 8) / 256.0).astype(F32)
    got = render(tex, st, lod)
    tex.release()
    want = sample_aos_trilinear(levels, st[:, 0], st[:, 1], lod, filt, wrap, wrap)
    bad = bits_mismatch(got, want)
    if verbose and bad.any():
        for i in np.nonzero(bad)[0][:8]:
            print("   s=%r t=%r lod=%r got=%s want=%s" % (st[i, 0], st[i, 1], lod[i], got[i], want[i]))
    return n, int(bad.sum())


_expr_progs = {}


def render_expr(tex, st, expr):
    """Like render() but with an arbitrary sampling expression of c.xy."""
    import moderngl
    ctx = context()
    if expr not in _expr_progs:
        prog = ctx.program(vertex_shader=VS, fragment_shader=FS % expr)
        vbo = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], F32).tobytes())
        _expr_progs[expr] = (prog, ctx.vertex_array(prog, [(vbo, "2f", "pos")]), vbo)
    prog, vao, _ = _expr_progs[expr]
    w, h = GRID
    cd = np.zeros((h * w, 4), F32)
    cd[:, :2] = st
    ctex = ctx.texture((w, h), 4, cd.tobytes(), dtype="f4")
    ctex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = ctx.texture((w, h), 4, dtype="f4")
    fbo = ctx.framebuffer([out])
    fbo.use()
    ctx.viewport = (0, 0, w, h)
    ctex.use(0)
    tex.use(1)
    prog["coords"].value = 0
    prog["tex"].value = 1
    vao.render(moderngl.TRIANGLE_STRIP)
    res = np.frombuffer(fbo.read(components=4, dtype="f4"), F32).reshape(-1, 4).copy()
    fbo.release(); out.release(); ctex.release()
    return res


def run_path_selection(rng):
    """min LINEAR / mag NEAREST vs min == mag LINEAR, implicit vs explicit lod.
    Rows with ~all mismatching are the SoA float path (not modelled here)."""
    import moderngl
    ctx = context()
    W, H = 7, 5
    data = rng.integers(0, 256, (H, W, 4), dtype=np.uint8)
    n = GRID[0] * GRID[1]
    st = rng.uniform(-3, 3, (n, 2)).astype(F32)
    want = sample_aos(texel_bytes(data, 4), st[:, 0], st[:, 1], "linear", "repeat", "repeat")
    rows = []
    for minf, magf, label in ((moderngl.LINEAR, moderngl.NEAREST, "min LINEAR, mag NEAREST"),
                              (moderngl.LINEAR, moderngl.LINEAR, "min LINEAR, mag LINEAR")):
        tex = ctx.texture((W, H), 4, data.tobytes())
        tex.filter = (minf, magf)
        for expr in ("texture(tex, c.xy)", "texture(tex, c.xy, 0.5)",
                     "textureLod(tex, c.xy, 0.5)",
                     "textureGrad(tex, c.xy, vec2(1, 0), vec2(0, 1))"):
            got = render_expr(tex, st, expr)
            rows.append((label, expr, n, int(bits_mismatch(got, want).sum())))
        tex.release()
    return rows


def run_base_pot(rng):
    """20x20 texture, textureLod(.., 3.0): level 3 is 2x2 but the npot REPEAT code
    runs because width0/height0 are not powers of two."""
    import moderngl
    ctx = context()
    data = rng.integers(0, 256, (20, 20, 4), dtype=np.uint8)
    tex = ctx.texture((20, 20), 4, data.tobytes())
    tex.build_mipmaps()
    lvl = texel_bytes(np.frombuffer(tex.read(level=3), np.uint8).reshape(2, 2, 4), 4)
    rows = []
    n = GRID[0] * GRID[1]
    for filt, mf, mag in (("linear", moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR),
                          ("nearest", moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST)):
        tex.filter = (mf, mag)
        st = make_coords(rng, 2, 2, n)
        got = render(tex, st, np.full(n, 3.0, F32))
        for name, pot in (("model: npot code (base size)", False), ("model: pot code (level size)", True)):
            want = (sample_bytes(lvl, st[:, 0], st[:, 1], filt, "repeat", "repeat", pot, pot)
                    .astype(F32) * RCP255).astype(F32)
            rows.append((filt, name, n, int(bits_mismatch(got, want).sum())))
    tex.release()
    return rows


def main():
    np.seterr(invalid="ignore", over="ignore")
    quick = "--quick" in sys.argv
    verbose = "-v" in sys.argv
    rng = np.random.default_rng(12345)
    ctx = context()
    print("renderer:", ctx.info["GL_RENDERER"], "|", ctx.info["GL_VERSION"])
    if os.environ.get("GALLIVM_PERF"):
        print("GALLIVM_PERF =", os.environ["GALLIVM_PERF"])
    sizes = [(1, 1), (3, 5), (16, 16), (7, 2), (4, 8), (5, 16), (64, 3)]
    if quick:
        sizes = [(1, 1), (3, 5), (16, 16), (7, 2)]
    rows = []
    for comps in (4, 1, 2, 3):
        for filt in ("nearest", "linear"):
            for wrap in ("repeat", "clamp"):
                for W, H in sizes:
                    if comps in (2, 3) and (W, H) not in ((3, 5), (16, 16)):
                        continue
                    n, bad = run_config(rng, W, H, comps, filt, wrap, verbose=verbose)
                    rows.append(("%s %dx%d" % ({4: "RGBA8", 1: "R8", 2: "RG8", 3: "RGB8"}[comps], W, H),
                                 filt, wrap, "RGBA", n, bad))
    for sw in ("RRR1", "0GB1", "ABGR"):
        for comps in (1, 4):
            n, bad = run_config(rng, 7, 2, comps, "linear", "repeat", swizzle=sw, verbose=verbose)
            rows.append(("%s 7x2" % ("R8" if comps == 1 else "RGBA8"), "linear", "repeat", sw, n, bad))
    for filt in ("nearest", "linear"):
        for wrap in ("repeat", "clamp"):
            for W, H in ((16, 16), (12, 5)):
                n, bad = run_trilinear(rng, W, H, 4, filt, wrap, verbose=verbose)
                rows.append(("RGBA8 %dx%d mip" % (W, H), filt + "_mipmap_linear (textureLod)", wrap, "RGBA", n, bad))
    print("%-18s %-36s %-7s %-5s %7s %10s" % ("texture", "filter", "wrap", "swz", "cases", "mismatch"))
    tot = totbad = 0
    for r in rows:
        print("%-18s %-36s %-7s %-5s %7d %10d" % r)
        tot += r[4]; totbad += r[5]
    print("total: %d cases, %d mismatches (float32 bits of all 4 channels)" % (tot, totbad))
    print()
    print("path selection (7x5 RGBA8, REPEAT, uniform coords in [-3,3]) vs the AoS bilinear model:")
    for r in run_path_selection(rng):
        print("  %-24s %-48s %6d %6d" % r)
    print("  (all-mismatch rows = SoA float path.  In the first row a few mismatches may appear in")
    print("   groups of 4: a 2x2 quad whose per-quad lod <= 0 took the mag filter NEAREST)")
    print()
    print("pot flag comes from the base level (20x20, level 3 = 2x2, REPEAT):")
    for r in run_base_pot(rng):
        print("  %-8s %-32s %6d %6d" % r)
    return 0 if totbad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
