#!/usr/bin/env python3
"""Derivatives, texture LOD / mip selection and glGenerateMipmap on Mesa 22.3.6 llvmpipe: a NumPy model
(float32, op by op) measured against the real driver through moderngl (headless EGL).

Standalone: needs only numpy + moderngl (+ Mesa's EGL/llvmpipe). Run it with any such Python, e.g.
    /work/main/.venv/bin/python notes/checks/derivatives_lod.py
It prints an agreement table (model vs llvmpipe) and, for the LOD model, how often some plausible
alternative hypotheses would have agreed (to show that the measurements discriminate).
See notes/llvmpipe-derivatives-lod.md for the algorithms and the Mesa source citations.
Runtime: about two minutes.
"""
import ctypes
import os
import sys

os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
if os.path.exists("/usr/share/glvnd/egl_vendor.d/50_mesa.json"):
    os.environ.setdefault("__EGL_VENDOR_LIBRARY_FILENAMES", "/usr/share/glvnd/egl_vendor.d/50_mesa.json")

import numpy as np
import moderngl as MG

f32 = np.float32
u32 = np.uint32


# ----------------------------------------------------------------------------------------------------------
# float helpers
# ----------------------------------------------------------------------------------------------------------
def fma(a, b, c):
    """float32 fused multiply-add (the product of two float32 is exact in float64; one rounding)."""
    return (np.asarray(a, np.float64) * np.asarray(b, np.float64) + np.asarray(c, np.float64)).astype(f32)


def bits(x):
    return np.asarray(x, f32).view(u32)


def f32_to_f16_rtz(x):
    """float32 -> float16 rounding toward zero (what llvmpipe's half-float render target store does)."""
    x = np.asarray(x, f32)
    h = x.astype(np.float16)
    over = np.abs(h.astype(f32)) > np.abs(x)
    return (h.view(np.uint16) - over.astype(np.uint16)).view(np.float16)


# ----------------------------------------------------------------------------------------------------------
# rasteriser + attribute setup (shared/reference/llvmpipe-22.3.md; lp_setup_tri.c, lp_state_setup.c,
# lp_bld_interp.c). Needed to know varyings at helper pixels and the texcoords of the mipmap blit.
# ----------------------------------------------------------------------------------------------------------
def tri_setup(W, H, P, vals):
    """P: 3 NDC (x, y) float32; vals: 3 x k attributes. Returns (edges, planes) or None (zero area)."""
    h = lambda n: f32(n / 2)
    win = [(fma(f32(p[0]), h(W), h(W)), fma(f32(p[1]), h(H), h(H))) for p in P]
    fx = [(int(np.rint(f32(f32(x - f32(0.5)) * f32(256)))), int(np.rint(f32(f32(y - f32(0.5)) * f32(256))))) for x, y in win]
    (x0, y0), (x1, y1), (x2, y2) = fx
    area = (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1)
    if area == 0:
        return None
    order = [0, 1, 2] if area > 0 else [1, 0, 2]          # GL default: last vertex provoking
    v = [fx[i] for i in order]; wv = [win[i] for i in order]; cv = [vals[i] for i in order]
    edges = []
    for i in range(3):
        xi, yi = v[i]; xj, yj = v[(i + 1) % 3]
        dcdx = yi - yj; dcdy = xi - xj; c = dcdx * xi - dcdy * yi
        if dcdx < 0 or (dcdx == 0 and dcdy > 0):
            c += 1
        edges.append((c, dcdx, dcdy))
    (X0, Y0), (X1, Y1), (X2, Y2) = wv
    dx01 = f32(X0 - X1); dy01 = f32(Y0 - Y1); dx20 = f32(X2 - X0); dy20 = f32(Y2 - Y0)
    ooa = f32(f32(1) / f32(f32(dx01 * dy20) - f32(dy01 * dx20)))
    dx20o, dy20o, dx01o, dy01o = f32(dx20 * ooa), f32(dy20 * ooa), f32(dx01 * ooa), f32(dy01 * ooa)
    planes = []
    for ch in range(len(cv[0])):
        a0, a1, a2 = f32(cv[0][ch]), f32(cv[1][ch]), f32(cv[2][ch])
        da01 = f32(a0 - a1); da20 = f32(a2 - a0)
        dadx = f32(f32(da01 * dy20o) - f32(da20 * dy01o)); dady = f32(f32(da20 * dx01o) - f32(da01 * dx20o))
        a0p = f32(a0 - f32(f32(dadx * f32(X0 - f32(0.5))) + f32(dady * f32(Y0 - f32(0.5)))))
        planes.append((a0p, dadx, dady))
    return edges, planes


def covered(edges, px, py):
    return all(c - dcdx * 256 * px + dcdy * 256 * py > 0 for c, dcdx, dcdy in edges)


def interp(plane, px, py):
    """Value at pixel (px, py) -- also at helper pixels, which are simply evaluated on the plane."""
    a0p, dadx, dady = plane
    return fma(dady, f32(py), fma(dadx, f32(px), a0p))


# ----------------------------------------------------------------------------------------------------------
# derivatives (lp_bld_quad.c lp_build_ddx / lp_build_ddy)
# ----------------------------------------------------------------------------------------------------------
def lanes(A):
    """[H, W] framebuffer array (row 0 = GL y 0) -> [H/2, W/2, 4] quad lanes TL, TR, BL, BR, where llvmpipe's
    'top' row is the quad's even (lower) GL y and 'left' the even x."""
    H, W = A.shape[:2]
    return A.reshape(H // 2, 2, W // 2, 2, *A.shape[2:]).swapaxes(1, 2).reshape(H // 2, W // 2, 4, *A.shape[2:])


def unlanes(Q):
    qh, qw = Q.shape[:2]
    return Q.reshape(qh, qw, 2, 2, *Q.shape[3:]).swapaxes(1, 2).reshape(qh * 2, qw * 2, *Q.shape[3:])


def ddx(v):
    """Per pixel: TR - TL on the quad's lower row (GL y even), BR - BL on its upper row."""
    q = lanes(v)
    top = (q[..., 1] - q[..., 0]).astype(f32); bot = (q[..., 3] - q[..., 2]).astype(f32)
    return unlanes(np.stack([top, top, bot, bot], -1))


def ddy(v):
    """Per pixel: BL - TL in the left column, BR - TR in the right column (= f(x, y+1) - f(x, y), y even)."""
    q = lanes(v)
    left = (q[..., 2] - q[..., 0]).astype(f32); right = (q[..., 3] - q[..., 1]).astype(f32)
    return unlanes(np.stack([left, right, left, right], -1))


def fwidth(v):
    return (np.abs(ddx(v)) + np.abs(ddy(v))).astype(f32)


# ----------------------------------------------------------------------------------------------------------
# LOD (lp_bld_sample.c lp_build_rho / lp_build_lod_selector / lp_build_*_mip_level(s), lp_bld_arit.c)
# ----------------------------------------------------------------------------------------------------------
def extract_exponent(x, bias=0):                  # lp_build_extract_exponent: ((bits >> 23) & 255) - (127 - bias)
    return ((bits(x) >> 23) & 255).astype(np.int64) - (127 - bias)


def extract_mantissa(x):                          # lp_build_extract_mantissa: (bits & 0x7fffff) | bits(1.0)
    return ((bits(x) & 0x7FFFFF) | 0x3F800000).astype(u32).view(f32)


def fast_log2(x):                                 # lp_build_fast_log2: float(e - 1) + m, one float add
    return (extract_exponent(x, -1).astype(f32) + extract_mantissa(x)).astype(f32)


def ilog2_sqrt(x):                                # lp_build_ilog2_sqrt: (exponent(x) + 1) >> 1 (arithmetic)
    return extract_exponent(x, 1) >> 1


def rho2_quad(s, t, W, H, opts=None):
    """Implicit derivatives, one value per quad. s, t: [..., 4] lanes (TL, TR, BL, BR)."""
    opts = opts or {}
    Wf, Hf = f32(W), f32(H)
    if opts.get('lanes') == 'BR':   # alternative hypothesis: derivatives taken at the BR pixel
        dsdx, dsdy = s[..., 3] - s[..., 2], s[..., 3] - s[..., 1]; dtdx, dtdy = t[..., 3] - t[..., 2], t[..., 3] - t[..., 1]
    else:                           # llvmpipe: lane 0 (TL) of each quad
        dsdx, dsdy = s[..., 1] - s[..., 0], s[..., 2] - s[..., 0]; dtdx, dtdy = t[..., 1] - t[..., 0], t[..., 2] - t[..., 0]
    dsdx, dsdy, dtdx, dtdy = (np.asarray(a, f32) for a in (dsdx, dsdy, dtdx, dtdy))
    if opts.get('rho') == 'approx':  # GALLIVM_PERF=rho_approx (not the default)
        r = np.maximum(np.maximum(np.abs(dsdx), np.abs(dsdy)) * Wf, np.maximum(np.abs(dtdx), np.abs(dtdy)) * Hf).astype(f32)
        return (r * r).astype(f32)
    sq = lambda d, n: (lambda a: (a * a).astype(f32))((d * n).astype(f32))
    rx = (sq(dsdx, Wf) + sq(dtdx, Hf)).astype(f32)
    ry = (sq(dsdy, Wf) + sq(dtdy, Hf)).astype(f32)
    return np.maximum(rx, ry)


def rho2_grad(dsdx, dtdx, dsdy, dtdy, W, H):
    """textureGrad: per pixel, from the pixel's own dPdx / dPdy; inf/NaN rho -> 0."""
    Wf, Hf = f32(W), f32(H)
    sq = lambda d, n: (lambda a: (a * a).astype(f32))((np.asarray(d, f32) * n).astype(f32))
    rx = (sq(dsdx, Wf) + sq(dtdx, Hf)).astype(f32)
    ry = (sq(dsdy, Wf) + sq(dtdy, Hf)).astype(f32)
    r = np.where(ry > rx, ry, rx)
    return np.where(np.isfinite(r), r, f32(0)).astype(f32)


def quantize_lod_bias(b):                         # util_quantize_lod_bias (u_math.h)
    b = min(max(b, -16.0), 16.0)
    return float(f32(np.sign(b) * np.floor(abs(b) * 256 + 0.5) / 256))


def select_levels(rho2, mip, img_min, img_mag, first, last, bias=None, explicit=None,
                  sampler_bias=0.0, min_lod=0.0, max_lod=1000.0, opts=None):
    """-> (level0, level1, lod_fpart float32, minified bool). mip in NONE/NEAREST/LINEAR; img_* NEAREST/LINEAR;
    first/last = the view's base and last level; bias = shader bias (txb); explicit = textureLod lod;
    sampler_bias already quantised; min_lod/max_lod = GL sampler values."""
    opts = opts or {}
    shape = np.shape(rho2 if explicit is None else explicit)
    zi = np.zeros(shape, np.int64); zf = np.zeros(shape, f32)
    if not (img_min != img_mag or mip != 'NONE'):
        return zi + first, zi + first, zf, np.zeros(shape, bool)      # no LOD computed at all
    min_lod = max(min_lod, 0.0)                                       # Mesa stores max(GL min_lod, 0)
    lod_equal = min_lod == max_lod
    apply_min = not lod_equal and min_lod > 0
    apply_max = not lod_equal and max_lod < 15                        # PIPE_MAX_TEXTURE_LEVELS - 1
    if lod_equal:
        lod = np.full(shape, f32(min_lod), f32)
    elif (explicit is None and bias is None and sampler_bias == 0 and not apply_max and not apply_min
          and mip in ('NONE', 'NEAREST') and opts.get('nearest_fast', True)):
        # special case without post-log2 adjustments (lp_bld_sample.c:877-903)
        ipart = ilog2_sqrt(rho2); pos = rho2 > 1
        if mip == 'NONE':
            return zi + first, zi + first, zf, pos
        l0 = np.clip(ipart + first, first, last)
        return l0, l0, zf, pos
    else:
        if explicit is not None:
            lod = np.asarray(explicit, f32)
        else:
            if opts.get('log2') == 'exact':
                with np.errstate(divide='ignore'):
                    lod = np.maximum(0.5 * np.log2(np.asarray(rho2, np.float64)), -1e9).astype(f32)
            else:
                lod = (fast_log2(rho2) * f32(0.5)).astype(f32)
            if bias is not None:
                lod = (lod + np.asarray(bias, f32)).astype(f32)
        if sampler_bias != 0:
            lod = (lod + f32(sampler_bias)).astype(f32)
        if apply_max:
            lod = np.minimum(lod, f32(max_lod))
        if apply_min:
            lod = np.maximum(lod, f32(min_lod))
    pos = lod > 0
    if mip == 'NONE':
        return zi + first, zi + first, zf, pos
    if mip == 'NEAREST':
        l0 = np.clip(np.rint(lod).astype(np.int64) + first, first, last)   # cvtps2dq: round half to even
        return l0, l0, zf, pos
    fl = np.floor(lod); fp = (lod - fl).astype(f32); l0 = fl.astype(np.int64) + first; l1 = l0 + 1
    lo = l0 < first
    l0 = np.where(lo, first, l0); l1 = np.where(lo, first, l1); fp = np.where(lo, f32(0), fp)
    hi = l0 >= last
    l0 = np.where(hi, last, l0); l1 = np.where(hi, last, l1); fp = np.where(hi, f32(0), fp)
    return l0, l1, fp.astype(f32), pos


def uses_aos(dtype, mode, mip, img_min, img_mag):
    """RGBA8 goes through the 8-bit AoS filter unless lods are per pixel (txb/txl/txd with a mip filter, or
    with min != mag) *and* min_img_filter != mag_img_filter (lp_bld_sample_soa.c:3524-3562, 3739-3748)."""
    if dtype != 'f1':
        return False
    per_element = mode in ('bias', 'lod', 'grad') and (mip != 'NONE' or img_min != img_mag)
    return (not per_element) or img_min == img_mag


def level_color(k, dtype):
    """Constant colour of mip level k used by the measurement (chosen so the mip weight is recoverable)."""
    if dtype == 'f1':
        return np.array([0 if k % 2 == 0 else 255, 255 if k % 2 == 0 else 0, 20 + 29 * k, 255 - 17 * k], np.int64)
    return np.array([k, k % 2, 1 - k % 2, 0.5 + 0.25 * k], f32)


def mip_output(l0, l1, fp, pos, mip, img_min, img_mag, dtype, aos=True, opts=None):
    """Result of sampling constant-colour levels: the mip-level lerp only.
    AoS (RGBA8): w8 = trunc(fpart * 256), c0 + ((w8 * (c1 - c0) + 128) >> 8); SoA: fma(fpart, c1 - c0, c0)."""
    opts = opts or {}
    L0, L1, FP, POS = (np.ravel(a) for a in (l0, l1, fp, pos))
    soa8 = dtype == 'f1' and not aos
    out = []
    for a, b, f, p in zip(L0, L1, FP, POS):
        c0 = level_color(a, dtype)
        if soa8:
            c0 = (c0.astype(f32) * f32(1 / 255)).astype(f32)        # lp_build_unsigned_norm_to_float
        if mip != 'LINEAR' or (img_min != img_mag and not p):      # magnification: no mip filter, level = first
            out.append(c0); continue
        c1 = level_color(b, dtype)
        if soa8:
            c1 = (c1.astype(f32) * f32(1 / 255)).astype(f32)
        if dtype == 'f1' and aos:
            w = int(np.rint(f * 256)) if opts.get('aos_weight') == 'round' else int(f32(f * f32(256)))
            w = max(w, 0) & 255
            out.append(c0 + ((w * (c1 - c0) + 128) >> 8))
        else:
            w = max(f, f32(0))
            out.append(fma(w, (c1 - c0).astype(f32), c0))
    return np.array(out).reshape(np.shape(l0) + (4,))


# ----------------------------------------------------------------------------------------------------------
# glGenerateMipmap (st_gen_mipmap.c -> util_gen_mipmap -> lp_blit -> util_blitter_blit: a textured rectangle)
# ----------------------------------------------------------------------------------------------------------
def blit_texcoords(dw, dh):
    """Per-pixel (s, t) of u_blitter's rectangle: NDC x1/dst_w*2-1 (C float), texcoords 0..1, drawn as a
    4-vertex fan -> lp_setup_vbuf rect() -> triangles (v0, v1, v2) and (v0, v2, v3)."""
    ndc = lambda v, n: f32(f32(f32(v) / f32(n)) * f32(2.0)) - f32(1.0)
    V = [(ndc(0, dw), ndc(0, dh), 0.0, 0.0), (ndc(dw, dw), ndc(0, dh), 1.0, 0.0),
         (ndc(dw, dw), ndc(dh, dh), 1.0, 1.0), (ndc(0, dw), ndc(dh, dh), 0.0, 1.0)]
    S = np.full((dh, dw), np.nan, f32); T = np.full((dh, dw), np.nan, f32)
    for tri in ((0, 1, 2), (0, 2, 3)):
        res = tri_setup(dw, dh, [V[i][:2] for i in tri], [V[i][2:] for i in tri])
        if res is None:
            continue
        edges, planes = res
        for y in range(dh):
            for x in range(dw):
                if covered(edges, x, y):
                    S[y, x] = interp(planes[0], x, y); T[y, x] = interp(planes[1], x, y)
    return S, T


def _aos_axis(s, n):          # 8-bit AoS bilinear, CLAMP_TO_EDGE
    u = np.rint((s * f32(n * 256)).astype(f32)).astype(np.int64) - 128
    i0 = u >> 8; w = u & 255
    return np.clip(i0, 0, n - 1), np.clip(i0 + 1, 0, n - 1), w


def _lerp8(w, a, b):
    return a + ((w * (b - a) + 128) >> 8)


def _soa_axis(s, n):          # float SoA bilinear, CLAMP_TO_EDGE (lp_build_sample_wrap_linear)
    c = (s * f32(n)).astype(f32); c = np.minimum(c, f32(n)); c = (c - f32(0.5)).astype(f32); c = np.maximum(c, f32(0))
    fl = np.floor(c); w = (c - fl).astype(f32); i0 = fl.astype(np.int64)
    return i0, np.minimum(i0 + 1, n - 1), w


def gen_level(src, dw, dh, dtype):
    """Next mip level from `src` [h, w, c] (uint8 for 'f1', float32 / float16 otherwise)."""
    S, T = blit_texcoords(dw, dh)
    sh, sw = src.shape[:2]
    if dtype == 'f1':
        Si = src.astype(np.int64)
        x0, x1, wx = _aos_axis(S, sw); y0, y1, wy = _aos_axis(T, sh)
        r0 = _lerp8(wx[..., None], Si[y0, x0], Si[y0, x1]); r1 = _lerp8(wx[..., None], Si[y1, x0], Si[y1, x1])
        return _lerp8(wy[..., None], r0, r1).astype(np.uint8)
    F = src.astype(f32)
    x0, x1, wx = _soa_axis(S, sw); y0, y1, wy = _soa_axis(T, sh)
    lerp = lambda w, a, b: fma(w, (b - a).astype(f32), a)
    r0 = lerp(wx[..., None], F[y0, x0], F[y0, x1]); r1 = lerp(wx[..., None], F[y1, x0], F[y1, x1])
    out = lerp(wy[..., None], r0, r1)
    return f32_to_f16_rtz(out) if dtype == 'f2' else out


# ----------------------------------------------------------------------------------------------------------
# measurement harness
# ----------------------------------------------------------------------------------------------------------
VS_FULL = """#version 450
in vec2 in_pos; void main(){ gl_Position = vec4(in_pos, 0.0, 1.0); }"""
FULLSCREEN = np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], 'f4')
GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, GL_TEXTURE_MAX_LEVEL, GL_TEXTURE_LOD_BIAS = 0x0DE1, 0x813C, 0x813D, 0x8501
_gl = None


def gl():
    """libOpenGL through GLVND: for the texture parameters moderngl does not expose (lod bias, base/max level)."""
    global _gl
    if _gl is None:
        for name in ("libOpenGL.so.0", "libGL.so.1"):
            try:
                _gl = ctypes.CDLL(name); break
            except OSError:
                pass
        _gl.glTexParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
        _gl.glTexParameterf.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_float]
    return _gl


def same_bits(a, b):
    return np.asarray(a, f32).view(u32) == np.asarray(b, f32).view(u32)


def render_full(ctx, fs, W, H, textures, viewport=None):
    prog = ctx.program(vertex_shader=VS_FULL, fragment_shader=fs)
    for unit, (name, tex) in enumerate(textures):
        if name in prog:
            prog[name] = unit
        tex.use(unit)
    vbo = ctx.buffer(FULLSCREEN.tobytes())
    vao = ctx.vertex_array(prog, [(vbo, '2f', 'in_pos')])
    ot = ctx.texture((W, H), 4, dtype='f4'); fbo = ctx.framebuffer([ot]); fbo.use()
    ctx.viewport = viewport or (0, 0, W, H); fbo.clear(); vao.render()
    img = np.frombuffer(fbo.read(components=4, dtype='f4'), f32).reshape(H, W, 4).copy()
    for o in (vao, vbo, prog, fbo, ot):
        o.release()
    return img


def check_derivatives_data(ctx, r, table):
    """Per-pixel random values fetched from a float texture: every derivative builtin, three viewports."""
    W, H = 64, 48
    v = (r.choice([-1, 1], (H, W)) * np.exp2(r.uniform(-10, 10, (H, W)))).astype(f32)
    dt = ctx.texture((W, H), 1, v.tobytes(), dtype='f4'); dt.filter = (MG.NEAREST, MG.NEAREST)
    pred = {'dFdx': ddx(v), 'dFdy': ddy(v), 'fwidth': fwidth(v), 'dFdxFine': ddx(v), 'dFdyFine': ddy(v),
            'dFdxCoarse': ddx(v), 'dFdyCoarse': ddy(v), 'fwidthFine': fwidth(v), 'fwidthCoarse': fwidth(v)}
    names = list(pred); res = {n: [0, 0] for n in names}
    for vp in [(0, 0, W, H), (1, 1, W - 1, H - 1), (3, 2, W - 5, H - 3)]:
        for i in range(0, len(names), 4):
            ex = [n + '(v)' for n in names[i:i + 4]] + ['0.0'] * (4 - len(names[i:i + 4]))
            fs = ("#version 450\nuniform sampler2D data; out vec4 f;\nvoid main(){ float v = texelFetch(data, "
                  "ivec2(gl_FragCoord.xy), 0).x; f = vec4(%s); }" % ", ".join(ex))
            img = render_full(ctx, fs, W, H, [('data', dt)], vp)
            x0, y0, w, h = vp
            for k, n in enumerate(names[i:i + 4]):
                ok = same_bits(img[y0:y0 + h, x0:x0 + w, k], pred[n][y0:y0 + h, x0:x0 + w])
                res[n][0] += int(ok.sum()); res[n][1] += ok.size
    dt.release()
    table.append(("derivatives of per-pixel random values: dFdx/dFdy/fwidth + Fine/Coarse, 3 viewports",
                  sum(a for a, b in res.values()), sum(b for a, b in res.values())))
    # rejected hypotheses: dFdy with the opposite sign; quads at odd x (e.g. aligned to the viewport origin)
    table.append(("  (hypothesis dFdy = f(y) - f(y+1) would agree on)", int(same_bits(-ddy(v), ddy(v)).sum()), v.size))
    vs = np.roll(v, -1, 1); alt = np.roll(ddx(vs), 1, 1)
    table.append(("  (hypothesis quads at odd x would agree on dFdx)", int(same_bits(alt, ddx(v)).sum()), v.size))


def check_varying_triangles(ctx, r, table):
    """Small triangles in 8x8 cells (most quads partly covered): varyings and derivatives of v, v*v, v*v*v,
    helper pixels evaluated on the plane equations."""
    W = H = 128; CS = 8
    tris, vv = [], []
    for cy in range(H // CS):
        for cx in range(W // CS):
            pts = np.stack([cx * CS + r.uniform(0.2, CS - 0.2, 3), cy * CS + r.uniform(0.2, CS - 0.2, 3)], -1)
            if r.random() < 0.3:
                pts = np.round(pts * 2) / 2
            tris.append((pts * 2 / np.array([W, H]) - 1).astype(f32)); vv.append(r.uniform(-8, 8, 3).astype(f32))
    tris = np.array(tris, f32); vv = np.array(vv, f32)
    vs = """#version 450
in vec2 in_pos; in float in_v; out float v; void main(){ gl_Position = vec4(in_pos, 0.0, 1.0); v = in_v; }"""
    exprs = [["v", "dFdx(v)", "dFdy(v)", "dFdx(v*v)"], ["dFdy(v*v)", "fwidth(v)", "dFdx(v*v*v)", "1.0"]]
    vbo = ctx.buffer(np.concatenate([tris, vv[..., None]], -1).reshape(-1, 3).tobytes())
    ot = ctx.texture((W, H), 4, dtype='f4'); fbo = ctx.framebuffer([ot])
    imgs = []
    for ex in exprs:
        prog = ctx.program(vertex_shader=vs, fragment_shader="#version 450\nin float v; out vec4 f; void main(){ f = vec4(%s); }" % ", ".join(ex))
        vao = ctx.vertex_array(prog, [(vbo, '2f 1f', 'in_pos', 'in_v')])
        fbo.use(); ctx.viewport = (0, 0, W, H); fbo.clear(-1e30, -1e30, -1e30, -1e30); vao.render()
        imgs.append(np.frombuffer(fbo.read(components=4, dtype='f4'), f32).reshape(H, W, 4).copy())
        vao.release(); prog.release()
    ref = np.concatenate(imgs, -1); names = exprs[0] + exprs[1]
    ok = tot = covok = covtot = helper_quads = 0
    for t in range(len(tris)):
        s = tri_setup(W, H, tris[t], vv[t][:, None])
        cy, cx = divmod(t, W // CS)
        if s is None:
            continue
        edges, planes = s
        for qy in range(cy * CS, cy * CS + CS, 2):
            for qx in range(cx * CS, cx * CS + CS, 2):
                cov = {(x, y): covered(edges, x, y) for y in (qy, qy + 1) for x in (qx, qx + 1)}
                if not any(cov.values()):
                    continue
                helper_quads += not all(cov.values())
                v = {k: interp(planes[0], *k) for k in cov}
                v2 = {k: f32(v[k] * v[k]) for k in cov}; v3 = {k: f32(v2[k] * v[k]) for k in cov}
                for (x, y), c in cov.items():
                    covtot += 1; covok += int(c == (ref[y, x, 7] == 1.0))
                    if not c:
                        continue
                    dx_ = lambda f: f32(f[(qx + 1, y)] - f[(qx, y)]); dy_ = lambda f: f32(f[(x, qy + 1)] - f[(x, qy)])
                    pred = [v[(x, y)], dx_(v), dy_(v), dx_(v2), dy_(v2), f32(abs(dx_(v)) + abs(dy_(v))), dx_(v3), f32(1)]
                    for k in range(8):
                        tot += 1; ok += int(same_bits(ref[y, x, k], pred[k]))
    for o in (vbo, fbo, ot):
        o.release()
    table.append((f"varyings on small triangles ({helper_quads} part-covered quads): v, d(v), d(v*v), d(v*v*v)", ok, tot))
    table.append(("  coverage of the same triangles", covok, covtot))


LOD_FS = """#version 330
uniform sampler2D data; uniform sampler2D grads; uniform sampler2D tex; out vec4 f;
void main(){ ivec2 p = ivec2(gl_FragCoord.xy); vec4 d = texelFetch(data, p, 0); vec4 g = texelFetch(grads, p, 0);
 f = %s; }"""
MODES = {'tex': 'texture(tex, d.xy)', 'bias': 'texture(tex, d.xy, d.z)', 'lod': 'textureLod(tex, d.xy, d.z)',
         'grad': 'textureGrad(tex, d.xy, g.xy, g.zw)'}
MIPF = {MG.NEAREST: ('NEAREST', 'NONE'), MG.LINEAR: ('LINEAR', 'NONE'),
        MG.NEAREST_MIPMAP_NEAREST: ('NEAREST', 'NEAREST'), MG.LINEAR_MIPMAP_NEAREST: ('LINEAR', 'NEAREST'),
        MG.NEAREST_MIPMAP_LINEAR: ('NEAREST', 'LINEAR'), MG.LINEAR_MIPMAP_LINEAR: ('LINEAR', 'LINEAR')}
FNAME = {MG.NEAREST: 'NEAREST', MG.LINEAR: 'LINEAR', MG.NEAREST_MIPMAP_NEAREST: 'NEAREST_MIPMAP_NEAREST',
         MG.LINEAR_MIPMAP_NEAREST: 'LINEAR_MIPMAP_NEAREST', MG.NEAREST_MIPMAP_LINEAR: 'NEAREST_MIPMAP_LINEAR',
         MG.LINEAR_MIPMAP_LINEAR: 'LINEAR_MIPMAP_LINEAR'}


def make_lod_inputs(r, FW, FH, TWb, THb, L):
    """Per quad: TL texcoord + designed derivatives (log2 rho in [-3, L+1.5], anisotropic, rotated; 35% exact
    powers of two incl. rho^2 = 2^odd ties); BR random. Per pixel: z = lod / bias (30% on .0/.5 ties), grads."""
    qh, qw = FH // 2, FW // 2; n = qh * qw
    lg = r.uniform(-3, L + 1.5, n); ang = r.uniform(0, 2 * np.pi, n); aniso = np.exp2(r.uniform(-3, 0, n))
    ang2 = ang + np.pi / 2 + r.normal(0, 0.3, n); mag = np.exp2(lg)
    dsdx = mag * np.cos(ang) / TWb; dtdx = mag * np.sin(ang) / THb
    dsdy = mag * aniso * np.cos(ang2) / TWb; dtdy = mag * aniso * np.sin(ang2) / THb
    s0 = r.uniform(0, 1, n); t0 = r.uniform(0, 1, n)
    ex = r.random(n) < 0.35; k = r.integers(-4, 2 * L + 3, n); odd = k % 2 == 1
    comp = np.where(odd, np.exp2((k - 1) / 2.0), np.exp2(k / 2.0))
    dsdx = np.where(ex, comp / TWb, dsdx); dtdx = np.where(ex, np.where(odd, comp / THb, 0), dtdx)
    sel = r.random(n) < 0.5
    dsdy = np.where(ex, np.where(sel, dsdx * 0.5, 0), dsdy); dtdy = np.where(ex, np.where(sel, dtdx * 0.5, comp / THb * 0.25), dtdy)
    s0 = np.where(ex, np.round(s0 * 64) / 64, s0); t0 = np.where(ex, np.round(t0 * 64) / 64, t0)
    Sq = np.stack([s0, s0 + dsdx, s0 + dsdy, r.uniform(0, 1, n)], -1).astype(f32).reshape(qh, qw, 4)
    Tq = np.stack([t0, t0 + dtdx, t0 + dtdy, r.uniform(0, 1, n)], -1).astype(f32).reshape(qh, qw, 4)
    Z = r.uniform(-2, L + 1, (FH, FW)); Z = np.where(r.random((FH, FW)) < 0.3, np.round(Z * 2) / 2, Z).astype(f32)
    G = np.exp2(r.uniform(-3, L + 1.5, (FH, FW, 4))) * r.choice([-1, 1], (FH, FW, 4))
    G[..., 0] /= TWb; G[..., 2] /= TWb; G[..., 1] /= THb; G[..., 3] /= THb
    G *= (r.random((FH, FW, 4)) < 0.9)
    exg = r.random((FH, FW)) < 0.3; kk = r.integers(-4, 2 * L + 3, (FH, FW))
    G[exg] = 0; G[exg, 0] = np.exp2(kk[exg] / 2.0) / TWb
    return unlanes(Sq), unlanes(Tq), Z, G.astype(f32)


def make_mip_texture(ctx, TW, TH, dtype, minf, magf, base=0, maxlev=1000, lod_bias=0.0):
    L = int(np.floor(np.log2(max(TW, TH)))) + 1
    tex = ctx.texture((TW, TH), 4, dtype=dtype)
    tex.build_mipmaps()                                   # allocates the levels (and sets BASE 0 / MAX 1000)
    for k in range(L):
        w, h = max(1, TW >> k), max(1, TH >> k)
        c = level_color(k, dtype)
        tex.write(np.broadcast_to(c.astype(np.uint8 if dtype == 'f1' else f32), (h, w, 4)).copy().tobytes(), level=k)
    tex.filter = (minf, magf)
    for pname, val, fn in ((GL_TEXTURE_BASE_LEVEL, base, 'i'), (GL_TEXTURE_MAX_LEVEL, maxlev, 'i'), (GL_TEXTURE_LOD_BIAS, lod_bias, 'f')):
        if (pname == GL_TEXTURE_MAX_LEVEL and val != 1000) or (pname != GL_TEXTURE_MAX_LEVEL and val):
            tex.use(7)
            (gl().glTexParameteri if fn == 'i' else gl().glTexParameterf)(GL_TEXTURE_2D, pname, val)
    return tex, L


VARIANTS = {  # alternative hypotheses, to show that the measurements discriminate
    'derivs from BR pixel': dict(lanes='BR'),
    'rho_approx (max |d|*size)': dict(rho='approx'),
    'exact log2': dict(log2='exact'),
    'NEAREST always iround(lod)': dict(nearest_fast=False),
    'AoS weight round(f*256)': dict(aos_weight='round'),
    'per-quad lod for txb/txl/txd': dict(perquad_explicit=True),
    'RGBA8 always AoS': dict(always_aos=True),
}


def predict_lod_case(S, T, Z, G, TWb, THb, dtype, minf, magf, mode, first, last, sb, mnl, mxl, opts=None):
    opts = opts or {}
    img_min, mip = MIPF[minf]; img_mag = MIPF[magf][0]
    kw = dict(sampler_bias=sb, min_lod=mnl, max_lod=mxl, opts=opts)
    pq = (lambda a: np.repeat(a[..., :1], 4, -1)) if opts.get('perquad_explicit') else (lambda a: a)
    if mode in ('tex', 'bias'):
        rho = np.repeat(rho2_quad(lanes(S), lanes(T), TWb, THb, opts)[..., None], 4, -1)   # one rho per quad
        out = select_levels(rho, mip, img_min, img_mag, first, last, bias=pq(lanes(Z)) if mode == 'bias' else None, **kw)
    elif mode == 'lod':
        out = select_levels(None, mip, img_min, img_mag, first, last, explicit=pq(lanes(Z)), **kw)
    else:
        Gl = [pq(lanes(G[..., i])) for i in range(4)]
        out = select_levels(rho2_grad(Gl[0], Gl[1], Gl[2], Gl[3], TWb, THb), mip, img_min, img_mag, first, last, **kw)
    aos = uses_aos(dtype, mode, mip, img_min, img_mag) or (dtype == 'f1' and opts.get('always_aos', False))
    return mip_output(*out, mip, img_min, img_mag, dtype, aos, opts), aos


def compare_lod(got, pred, dtype, aos):
    if dtype == 'f1' and aos:
        return (np.rint(got.astype(np.float64) * 255).astype(np.int64) == pred).all(-1)
    return same_bits(got, np.asarray(pred, f32)).all(-1)


def run_lod_case(ctx, r, TW, TH, dtype, minf, magf, mode, base=0, maxlev=1000, samp=None, lod_bias=0.0, FW=64, FH=64):
    tex, L = make_mip_texture(ctx, TW, TH, dtype, minf, magf, base, maxlev, lod_bias)
    first, last = base, min(maxlev, L - 1)
    TWb, THb = max(1, TW >> base), max(1, TH >> base)
    S, T, Z, G = make_lod_inputs(r, FW, FH, TWb, THb, L - base)
    dtex = ctx.texture((FW, FH), 4, np.stack([S, T, Z, np.zeros_like(Z)], -1).astype(f32).tobytes(), dtype='f4')
    gtex = ctx.texture((FW, FH), 4, G.tobytes(), dtype='f4')
    for t in (dtex, gtex):
        t.filter = (MG.NEAREST, MG.NEAREST)
    mnl, mxl = (0.0, 1000.0) if samp is None else samp
    sampler = None
    if samp is not None:
        sampler = ctx.sampler(texture=tex, filter=(minf, magf), min_lod=mnl, max_lod=mxl)
    sb = quantize_lod_bias(lod_bias) if lod_bias else 0.0
    prog_textures = [('data', dtex), ('grads', gtex), ('tex', tex)]
    if sampler is not None:
        sampler.use(2)
    img = render_full_keep_sampler(ctx, LOD_FS % MODES[mode], FW, FH, prog_textures, sampler)
    got = lanes(img)
    pred, aos = predict_lod_case(S, T, Z, G, TWb, THb, dtype, minf, magf, mode, first, last, sb, mnl, mxl)
    ok = compare_lod(got, pred, dtype, aos)
    alts = {}
    for name, o in VARIANTS.items():
        p2, aos2 = predict_lod_case(S, T, Z, G, TWb, THb, dtype, minf, magf, mode, first, last, sb, mnl, mxl, o)
        alts[name] = compare_lod(got, p2, dtype, aos2)
    if sampler is not None:
        sampler.release()
    for o in (tex, dtex, gtex):
        o.release()
    return ok, alts


def render_full_keep_sampler(ctx, fs, W, H, textures, sampler):
    prog = ctx.program(vertex_shader=VS_FULL, fragment_shader=fs)
    for unit, (name, tex) in enumerate(textures):
        if name in prog:
            prog[name] = unit
        tex.use(unit)
    if sampler is not None:
        sampler.use(2)
    vbo = ctx.buffer(FULLSCREEN.tobytes()); vao = ctx.vertex_array(prog, [(vbo, '2f', 'in_pos')])
    ot = ctx.texture((W, H), 4, dtype='f4'); fbo = ctx.framebuffer([ot]); fbo.use()
    ctx.viewport = (0, 0, W, H); fbo.clear(); vao.render()
    img = np.frombuffer(fbo.read(components=4, dtype='f4'), f32).reshape(H, W, 4).copy()
    if sampler is not None:
        sampler.clear(2)
    for o in (vao, vbo, prog, fbo, ot):
        o.release()
    return img


def check_lod(ctx, r, table):
    cases = []
    for (TW, TH) in [(64, 64), (37, 23), (256, 8), (5, 100)]:
        for dtype in ('f1', 'f4'):
            for minf in (MG.NEAREST_MIPMAP_NEAREST, MG.LINEAR_MIPMAP_NEAREST, MG.NEAREST_MIPMAP_LINEAR, MG.LINEAR_MIPMAP_LINEAR):
                for magf in (MG.LINEAR, MG.NEAREST):
                    for mode in MODES:
                        cases.append(dict(TW=TW, TH=TH, dtype=dtype, minf=minf, magf=magf, mode=mode))
    for dtype in ('f1', 'f4'):
        for minf in (MG.NEAREST_MIPMAP_NEAREST, MG.LINEAR_MIPMAP_LINEAR, MG.NEAREST_MIPMAP_LINEAR):
            for mode in MODES:
                for extra in (dict(base=1), dict(base=2, maxlev=4), dict(samp=(0.0, 3.25)), dict(samp=(1.5, 1000.0)),
                              dict(samp=(-2.0, 4.0)), dict(samp=(2.0, 2.0)), dict(lod_bias=1.5), dict(lod_bias=-0.75),
                              dict(lod_bias=0.3)):
                    cases.append(dict(TW=48, TH=80, dtype=dtype, minf=minf, magf=MG.LINEAR, mode=mode, **extra))
    rows = {}; alt_tot = {k: [0, 0] for k in VARIANTS}
    for c in cases:
        c = dict(c)
        args = [c.pop(k) for k in ('TW', 'TH', 'dtype', 'minf', 'magf', 'mode')]
        ok, alts = run_lod_case(ctx, r, *args, **c)
        dtype, minf, magf, mode = args[2:]
        key = (mode, dtype, FNAME[minf] + '/' + FNAME[magf], 'sampler/levels' if c else '')
        a = rows.setdefault(key, [0, 0, 0]); a[0] += int(ok.sum()); a[1] += ok.size; a[2] += 1
        for k, v in alts.items():
            alt_tot[k][0] += int(v.sum()); alt_tot[k][1] += v.size
        if not ok.all():
            print("LOD MISMATCH", args, c, int((~ok).sum()), "quads")
    for mode in MODES:
        for dtype in ('f1', 'f4'):
            sub = [(k, v) for k, v in rows.items() if k[0] == mode and k[1] == dtype]
            a = sum(v[0] for k, v in sub); b = sum(v[1] for k, v in sub); nc = sum(v[2] for k, v in sub)
            what = {'tex': 'texture() (implicit, per quad)', 'bias': 'texture(, bias)', 'lod': 'textureLod', 'grad': 'textureGrad'}[mode]
            table.append((f"LOD {what}, {'RGBA8' if dtype == 'f1' else 'RGBA32F'}: {nc} cases x 4096 px", a, b))
    for k, (a, b) in alt_tot.items():
        table.append((f"  (hypothesis '{k}' would agree on)", a, b))
    return rows


def check_lod_triangles(ctx, r, table):
    """texture() on small triangles: the LOD of partly covered quads uses helper-pixel texcoords (plane values)."""
    FW = FH = 128; CS = 8; TW, TH = 64, 32
    for dtype in ('f4', 'f1'):
        tex, L = make_mip_texture(ctx, TW, TH, dtype, MG.LINEAR_MIPMAP_LINEAR, MG.LINEAR)
        tris, uvs = [], []
        for cy in range(FH // CS):
            for cx in range(FW // CS):
                pts = np.stack([cx * CS + r.uniform(0.2, CS - 0.2, 3), cy * CS + r.uniform(0.2, CS - 0.2, 3)], -1)
                tris.append((pts * 2 / np.array([FW, FH]) - 1).astype(f32))
                uvs.append((r.uniform(0, 1, (3, 2)) * np.exp2(r.uniform(-4, 4))).astype(f32))
        tris = np.array(tris, f32); uvs = np.array(uvs, f32)
        vs = """#version 330
in vec2 in_pos; in vec2 in_uv; out vec2 uv; void main(){ gl_Position = vec4(in_pos, 0.0, 1.0); uv = in_uv; }"""
        fs = """#version 330
uniform sampler2D tex; in vec2 uv; out vec4 f; void main(){ f = texture(tex, uv); }"""
        prog = ctx.program(vertex_shader=vs, fragment_shader=fs); prog['tex'] = 0; tex.use(0)
        vbo = ctx.buffer(np.concatenate([tris, uvs], -1).reshape(-1, 4).tobytes())
        vao = ctx.vertex_array(prog, [(vbo, '2f 2f', 'in_pos', 'in_uv')])
        ot = ctx.texture((FW, FH), 4, dtype='f4'); fbo = ctx.framebuffer([ot]); fbo.use()
        ctx.viewport = (0, 0, FW, FH); fbo.clear(-1, -1, -1, -1); vao.render()
        img = np.frombuffer(fbo.read(components=4, dtype='f4'), f32).reshape(FH, FW, 4)
        ok = tot = 0
        for t in range(len(tris)):
            s = tri_setup(FW, FH, tris[t], uvs[t])
            if s is None:
                continue
            edges, planes = s
            cy, cx = divmod(t, FW // CS)
            for qy in range(cy * CS, cy * CS + CS, 2):
                for qx in range(cx * CS, cx * CS + CS, 2):
                    px = [(qx, qy), (qx + 1, qy), (qx, qy + 1), (qx + 1, qy + 1)]
                    cov = [covered(edges, x, y) for x, y in px]
                    if not any(cov):
                        continue
                    sl = np.array([interp(planes[0], x, y) for x, y in px], f32)
                    tl = np.array([interp(planes[1], x, y) for x, y in px], f32)
                    rho = rho2_quad(sl, tl, TW, TH)
                    out = select_levels(np.array([rho]), 'LINEAR', 'LINEAR', 'LINEAR', 0, L - 1)
                    p = mip_output(*out, 'LINEAR', 'LINEAR', 'LINEAR', dtype, True)[0]
                    for (x, y), c in zip(px, cov):
                        if c:
                            tot += 1
                            g = img[y, x]
                            ok += int((np.rint(g * 255).astype(np.int64) == p).all() if dtype == 'f1' else same_bits(g, p).all())
        for o in (vao, vbo, prog, fbo, ot, tex):
            o.release()
        table.append((f"texture() LOD on small triangles (helper texcoords), {'RGBA8' if dtype == 'f1' else 'RGBA32F'}", ok, tot))


def check_minmag(ctx, r, table):
    """Which filter a quad uses when min != mag: minified iff rho^2 > 1 (no bias) / lod > 0 (with bias)."""
    FW = FH = 64; TW = TH = 16; agree = total = 0
    chk = ((np.arange(TW)[None, :] + np.arange(TH)[:, None]) % 2).astype(np.float64)
    arr = np.zeros((TH, TW, 4)); arr[..., 0] = chk; arr[..., 3] = 1
    for dtype in ('f1', 'f4'):
        for minf, magf, mip in ((MG.NEAREST, MG.LINEAR, False), (MG.LINEAR, MG.NEAREST, False),
                                (MG.LINEAR_MIPMAP_NEAREST, MG.NEAREST, True), (MG.NEAREST_MIPMAP_NEAREST, MG.LINEAR, True)):
            for mode in ('tex', 'bias'):
                data = (arr * 255).astype(np.uint8) if dtype == 'f1' else arr.astype(f32)
                tex = ctx.texture((TW, TH), 4, data.tobytes(), dtype=dtype)
                if mip:
                    tex.build_mipmaps()
                    for k in range(1, 5):
                        w = TW >> k
                        tex.write((np.full((w, w, 4), 0.5) * (255 if dtype == 'f1' else 1)).astype(data.dtype).tobytes(), level=k)
                tex.filter = (minf, magf)
                qh, qw = FH // 2, FW // 2; n = qh * qw
                s0 = (r.integers(2, 14, n) / TW).astype(f32); t0 = (r.integers(2, 14, n) / TH).astype(f32)
                u = np.where(r.random(n) < 0.2, 0.0, r.uniform(-0.02, 0.02, n))
                ang = np.where(r.random(n) < 0.3, 0.0, r.uniform(0, 2 * np.pi, n)); d = np.exp2(u) / TW
                S = np.stack([s0, s0 + d * np.cos(ang), s0 - d * np.sin(ang) * 0.5, s0], -1).astype(f32)
                T = np.stack([t0, t0 + d * np.sin(ang), t0 + d * np.cos(ang) * 0.5, t0], -1).astype(f32)
                Z = r.choice([0.0, 0.25, -0.25, 0.01, -0.01], n).astype(f32)
                D = np.stack([unlanes(S.reshape(qh, qw, 4)), unlanes(T.reshape(qh, qw, 4)),
                              unlanes(np.repeat(Z[:, None], 4, 1).reshape(qh, qw, 4)), np.zeros((FH, FW))], -1).astype(f32)
                dtex = ctx.texture((FW, FH), 4, D.tobytes(), dtype='f4'); dtex.filter = (MG.NEAREST, MG.NEAREST)
                img = render_full(ctx, LOD_FS % MODES[mode], FW, FH, [('data', dtex), ('grads', dtex), ('tex', tex)])
                is_lin = np.abs(lanes(img[..., 0])[..., 0].ravel() - 0.5) < 0.1     # TL samples a texel corner
                rho = rho2_quad(S.reshape(qh, qw, 4), T.reshape(qh, qw, 4), TW, TH).ravel()
                minified = rho > 1 if mode == 'tex' else ((fast_log2(rho) * f32(0.5)).astype(f32) + Z).astype(f32) > 0
                pred_lin = minified if MIPF[minf][0] == 'LINEAR' else ~minified
                agree += int((pred_lin == is_lin).sum()); total += n
                tex.release(); dtex.release()
    table.append(("min/mag switch near rho^2 = 1: minified iff rho^2 > 1 (lod > 0 with bias)", agree, total))


def check_texture_size(ctx, r, table):
    FW = FH = 16; agree = total = 0
    fs = """#version 330
uniform sampler2D data; uniform sampler2D tex; out vec4 f;
void main(){ ivec2 p = ivec2(gl_FragCoord.xy); vec4 d = texelFetch(data, p, 0); f = vec4(textureSize(tex, int(d.z)), textureSize(tex, 0)); }"""
    for (TW, TH, base) in ((37, 23, 0), (64, 16, 1), (5, 100, 2)):
        tex = ctx.texture((TW, TH), 4); tex.build_mipmaps()
        if base:
            tex.use(7); gl().glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, base)
        Z = r.integers(0, 7, (FH, FW)).astype(f32)
        dtex = ctx.texture((FW, FH), 4, np.stack([Z * 0, Z * 0, Z, Z * 0], -1).astype(f32).tobytes(), dtype='f4')
        img = render_full(ctx, fs, FW, FH, [('data', dtex), ('tex', tex)])
        last = int(np.floor(np.log2(max(TW, TH))))
        Z0 = Z.copy()                                   # lod of lane 0 of each 8-pixel vector (2 quads, 4x2 px)
        for by in range(0, FH, 2):
            for bx in range(0, FW, 4):
                Z0[by:by + 2, bx:bx + 4] = Z[by, bx]
        lv = Z0.astype(int) + base; inr = (lv >= base) & (lv <= last)
        pred = np.stack([np.maximum(1, TW >> lv) * inr, np.maximum(1, TH >> lv) * inr,
                         np.full_like(lv, max(1, TW >> base)), np.full_like(lv, max(1, TH >> base))], -1)
        ok = (img == pred).all(-1); agree += int(ok.sum()); total += ok.size
        tex.release(); dtex.release()
    table.append(("textureSize(tex, lod): lod of lane 0 of each 8-px vector; 0 outside [base, last]", agree, total))


def check_mipmaps(ctx, r, table):
    sizes = [(4, 4), (5, 3), (16, 16), (17, 9), (1, 13), (64, 3), (100, 37), (7, 7), (33, 65), (300, 5), (513, 2), (23, 41), (129, 127)]
    npdt = {'f1': np.uint8, 'f4': f32, 'f2': np.float16}
    for dtype in ('f1', 'f4', 'f2'):
        agree = total = 0; nlev = 0
        for comps in ((4,) if dtype != 'f1' else (4, 3, 1)):
            for (W, H) in (sizes if dtype != 'f2' else sizes[:8]):
                base = (r.integers(0, 256, (H, W, comps)).astype(np.uint8) if dtype == 'f1'
                        else r.uniform(-2, 2, (H, W, comps)).astype(npdt[dtype]))
                tex = ctx.texture((W, H), comps, base.tobytes(), dtype=dtype); tex.build_mipmaps()
                L = int(np.floor(np.log2(max(W, H)))) + 1; prev = base
                for k in range(1, L):
                    w, h = max(1, W >> k), max(1, H >> k)
                    got = np.frombuffer(tex.read(level=k), npdt[dtype]).reshape(h, w, comps)
                    pred = gen_level(prev, w, h, dtype)
                    ok = (got == pred).all(-1) if dtype != 'f4' else same_bits(got, pred).all(-1)
                    agree += int(ok.sum()); total += ok.size; nlev += 1
                    prev = got.copy()
                tex.release()
        name = {'f1': 'RGBA8/RGB8/R8', 'f4': 'RGBA32F', 'f2': 'RGBA16F (RTZ store)'}[dtype]
        table.append((f"build_mipmaps {name}: {nlev} levels, each from the previous one", agree, total))
    # the rejected box-filter hypothesis on even sizes (RGBA8)
    base = r.integers(0, 256, (16, 16, 4)).astype(np.uint8)
    tex = ctx.texture((16, 16), 4, base.tobytes()); tex.build_mipmaps()
    got = np.frombuffer(tex.read(level=1), np.uint8).reshape(8, 8, 4).astype(np.int64)
    b = base.astype(np.int64)
    box = (b[0::2, 0::2] + b[0::2, 1::2] + b[1::2, 0::2] + b[1::2, 1::2] + 2) // 4
    table.append(("  (hypothesis 2x2 box (a+b+c+d+2)>>2, 16x16 -> 8x8, would agree on)", int((got == box).all(-1).sum()), 64))
    tex.release()


def main():
    ctx = MG.create_standalone_context(backend="egl", require=330)
    print(ctx.info["GL_RENDERER"], "|", ctx.info["GL_VERSION"])
    r = np.random.default_rng(int(sys.argv[1]) if len(sys.argv) > 1 else 12345)
    table = []
    check_derivatives_data(ctx, r, table)
    check_varying_triangles(ctx, r, table)
    check_lod(ctx, r, table)
    check_lod_triangles(ctx, r, table)
    check_minmag(ctx, r, table)
    check_texture_size(ctx, r, table)
    check_mipmaps(ctx, r, table)
    width = max(len(t[0]) for t in table)
    print(f"{'check':{width}s}  {'agree':>9s} / {'total':<9s}   %")
    for name, a, b in table:
        print(f"{name:{width}s}  {a:9d} / {b:<9d} {100.0 * a / max(b, 1):7.3f}")


if __name__ == "__main__":
    main()
