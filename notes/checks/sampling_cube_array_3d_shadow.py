#!/usr/bin/env python3
"""Cube maps, 2D array textures, 3D textures and depth/shadow textures on Mesa 22.3.6 llvmpipe:
a NumPy model (float32, op by op, DAZ/FTZ) measured bit-exactly against the real driver through
moderngl (headless EGL). Companion of notes/llvmpipe-sampling-cube-array-3d-shadow.md.

Standalone: numpy + moderngl only. Run with any such Python, e.g.
    /work/main/.venv/bin/python notes/checks/sampling_cube_array_3d_shadow.py          # full (~2.5 min)
    /work/main/.venv/bin/python notes/checks/sampling_cube_array_3d_shadow.py --quick  # ~20 s
It prints an agreement table (model vs llvmpipe) and an ablation table (the same lookups re-predicted
with one rule changed, to show that the measurements pin the rules down).

Source: Debian tag mesa-22.3.6-1+deb12u1, src/gallium/auxiliary/gallivm/lp_bld_sample.c
(lp_build_cube_lookup, lp_build_cube_new_coords, lp_build_rho, lp_build_lod_selector),
lp_bld_sample_soa.c (lp_build_sample_image_linear seamless branch, lp_build_sample_comparefunc,
lp_build_masklerp2d, lp_build_layer_coord, lp_build_sample_common, lp_build_sample_general),
lp_bld_sample_aos.c, src/mesa/main/pack.c (_mesa_unpack_depth_span), u_blitter.c (mipmaps).
"""
import ctypes
import os
import sys

os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
if os.path.exists("/usr/share/glvnd/egl_vendor.d/50_mesa.json"):
    os.environ.setdefault("__EGL_VENDOR_LIBRARY_FILENAMES", "/usr/share/glvnd/egl_vendor.d/50_mesa.json")

import numpy as np

# Switches used only by the ablation table; the model proper has them all at their defaults.
DEFAULT_OPT = dict(seamless_model=True, corner_per_vector=True, cube_coord="half_over_ma", cube_lod="derivs",
                   shadow_lerp="masklerp", ref_clamp=True, proj="rcp_mul", layer_round="rne", rho3d_r=True,
                   cube_aos_linear=False)
OPT = dict(DEFAULT_OPT)

# ====================================================================================================
# prim.py
# ====================================================================================================
F32 = np.float32; I32 = np.int32
INT_MIN = np.int32(-2**31)
TINY = F32(2.0**-126)
def daz(x):
    x = np.asarray(x, F32)
    return np.where((np.abs(x) < TINY) & (x != 0), np.copysign(F32(0), x), x).astype(F32)
ftz = daz
def mul(a, b):
    with np.errstate(all="ignore"): return ftz(daz(a) * daz(b))
def add(a, b):
    with np.errstate(all="ignore"): return ftz(daz(a) + daz(b))
def sub(a, b):
    with np.errstate(all="ignore"): return ftz(daz(a) - daz(b))
def div(a, b):
    with np.errstate(all="ignore"): return ftz(daz(a) / daz(b))
def fma(a, b, c):
    a, b, c = daz(a), daz(b), daz(c)
    with np.errstate(all="ignore"):
        p = a.astype(np.float64) * b.astype(np.float64)
        cd = c.astype(np.float64)
        s = p + cd
        bp = s - p
        e = (p - (s - bp)) + (cd - bp)
        even = (s.view(np.int64) & 1) == 0
        fix = (e != 0) & even & np.isfinite(s)
        s = np.where(fix, np.nextafter(s, np.where(e > 0, np.inf, -np.inf)), s)
        return ftz(s.astype(F32))
def floor(a): return np.floor(daz(a)).astype(F32)
def minps(a, b):
    a, b = daz(a), daz(b); return np.where(a < b, a, b).astype(F32)
def maxps(a, b):
    a, b = daz(a), daz(b); return np.where(a > b, a, b).astype(F32)
def fabs(a): return np.abs(np.asarray(a, F32)).astype(F32)
def fptosi(a):
    a = np.asarray(a, F32)
    with np.errstate(all="ignore"):
        ok = np.isfinite(a) & (a < F32(2.0**31)) & (a >= F32(-2.0**31))
        t = np.where(ok, np.trunc(np.where(ok, a, 0)), 0).astype(np.int64)
    return np.where(ok, t, INT_MIN).astype(I32)
def cvtps2dq(a):
    a = daz(a)
    with np.errstate(all="ignore"):
        ok = np.isfinite(a) & (a < F32(2.0**31)) & (a >= F32(-2.0**31))
        t = np.where(ok, np.rint(np.where(ok, a, 0)), 0).astype(np.int64)
    return np.where(ok, t, INT_MIN).astype(I32)
def iadd(a, b): return ((np.asarray(a, np.int64) + b + 2**31) % 2**32 - 2**31).astype(I32)
def ugt(a, b): a, b = daz(a), daz(b); return ~(a <= b)
def uge(a, b): a, b = daz(a), daz(b); return ~(a < b)
def bits(a): return np.asarray(a, F32).view(np.uint32)
def fromb(u): return np.asarray(u, np.uint32).view(F32)
def ifloor_fract(c):
    fl = floor(c); return fptosi(fl), sub(c, fl)

# ====================================================================================================
# cube.py
# ====================================================================================================
SIGN = np.uint32(0x80000000)
LAST_OOB = None
def cube_lookup(s, t, r, need_derivs=False):
    """lp_bld_sample.c lp_build_cube_lookup. returns face (int), sc, tc (face coords) [+ ma, face_s, face_t, ima]"""
    s, t, r = (np.asarray(v, F32) for v in (s, t, r))
    as_, at, ar = fabs(s), fabs(t), fabs(r)
    as_gt_at = ugt(as_, at)
    maxasat = maxps(as_, at)
    ar_ge = uge(ar, maxasat)
    ma = np.where(ar_ge, r, np.where(as_gt_at, s, t)).astype(F32)
    sb = bits(ma) & SIGN
    snewx = fromb(sb ^ (bits(r) ^ SIGN)); tnewx = fromb(bits(t) ^ SIGN)
    snewy = s; tnewy = fromb(sb ^ bits(r))
    snewz = fromb(sb ^ bits(s)); tnewz = tnewx
    fs = np.where(ar_ge, snewz, np.where(as_gt_at, snewx, snewy)).astype(F32)
    ft = np.where(ar_ge, tnewz, np.where(as_gt_at, tnewx, tnewy)).astype(F32)
    face = np.where(ar_ge, 4, np.where(as_gt_at, 0, 2)).astype(np.int32) | (sb >> 31).astype(np.int32)
    if need_derivs:
        ima = div(F32(1), ma)
        imahalf = mul(F32(0.5), ima)
        imapos = fabs(imahalf)
    else:
        ama = fabs(ma)
        imapos = np.where(ugt(ama, F32(0)), div(F32(0.5), ama), F32(0)).astype(F32)
        ima = imahalf = None
    if OPT["cube_coord"] == "div_then_half":      # (ablation) (sc/|ma| + 1) / 2
        ama = fabs(ma)
        sc = add(mul(div(fs, ama), F32(0.5)), F32(0.5)); tc = add(mul(div(ft, ama), F32(0.5)), F32(0.5))
    else:
        sc = add(mul(fs, imapos), F32(0.5))
        tc = add(mul(ft, imapos), F32(0.5))
    return dict(face=face, s=sc, t=tc, ma=ma, fs=fs, ft=ft, ima=ima, imahalf=imahalf,
                as_gt_at=as_gt_at, ar_ge=ar_ge)

def cube_new_coords(face, x0, x1, y0, y1, mx):
    face = face.astype(np.int32)
    sel = face == 5
    tmpsel = np.where(sel, 0, 1)
    f2345 = face > 1
    fa1 = face & 1
    nf = [None] * 4
    nf[0] = np.where(f2345, tmpsel, fa1 + 4)
    nf[1] = nf[0] ^ 1
    f23 = (face & ~4) > 1
    nf[3] = np.where(f23, face + 2, 3)
    nf[2] = nf[3] ^ 1
    f2 = face == 2
    nx = [[None, None] for _ in range(4)]
    ny = [[None, None] for _ in range(4)]
    for j, yy in ((0, y0), (1, y1)):
        tmp = np.where(f2, mx - yy, yy)
        nx[1][j] = np.where(f23, tmp, 0)
        nx[0][j] = mx - nx[1][j]
    fand1 = fa1 == 1
    tmpsel = np.where(fand1, 0, mx)
    for j, xx in ((0, x0), (1, x1)):
        tmp = np.where(fand1, mx - xx, xx)
        nx[3][j] = np.where(f2345, tmp, tmpsel)
        nx[2][j] = np.where(f23, mx - nx[3][j], nx[3][j])
    tmp = np.where(f2, 0, mx)
    ny[0][0] = np.where(f23, tmp, y0); ny[1][0] = ny[0][0]
    ny[0][1] = np.where(f23, tmp, y1); ny[1][1] = ny[0][1]
    for j, xx in ((0, x0), (1, x1)):
        tmpsel = np.where(fand1, mx - xx, xx)
        tmp = np.where(fand1, mx, 0)
        ny[3][j] = np.where(f2345, tmp, tmpsel)
        ny[2][j] = np.where(f23, ny[3][j], mx - ny[3][j])
    return nf, nx, ny

ONE_THIRD = F32(1.0 / 3.0)

def lerp(w, v0, v1):
    return fma(w, sub(v1, v0), v0)

def seamless_linear(levelimg, face, s, t, vec_ids, linear_mask=None, compare=None):
    """lp_build_sample_image_linear, seamless branch. levelimg: (6, n, n, 4) float texels.
    compare: None or function(texel_r)->bool mask (ref FUNC texel)."""
    n = levelimg.shape[1]
    nf_ = F32(n)
    mx = n - 1
    c0 = sub(mul(maxps(s, F32(0)), nf_), F32(0.5))
    x0, sf = ifloor_fract(c0); x1 = iadd(x0, 1)
    c1 = sub(mul(maxps(t, F32(0)), nf_), F32(0.5))
    y0, tf = ifloor_fract(c1); y1 = iadd(y0, 1)
    fo = [x0 < 0, x1 > mx, y0 < 0, y1 > mx]
    y0c = np.maximum(y0, 0); y1c = np.minimum(y1, mx)
    nf, nx, ny = cube_new_coords(face, x0, x1, y0c, y1c, mx)
    x00 = np.where(fo[0], nx[0][0], x0); y00 = np.where(fo[0], ny[0][0], y0c)
    x10 = np.where(fo[0], nx[0][1], x0); y10 = np.where(fo[0], ny[0][1], y1c)
    x01 = np.where(fo[1], nx[1][0], x1); y01 = np.where(fo[1], ny[1][0], y0c)
    x11 = np.where(fo[1], nx[1][1], x1); y11 = np.where(fo[1], ny[1][1], y1c)
    z00 = z10 = np.where(fo[0], nf[0], face)
    z01 = z11 = np.where(fo[1], nf[1], face)
    ym_nxm = fo[2] & ~fo[0]; ym_nxp = fo[2] & ~fo[1]
    yp_nxm = fo[3] & ~fo[0]; yp_nxp = fo[3] & ~fo[1]
    x00 = np.where(ym_nxm, nx[2][0], x00); y00 = np.where(ym_nxm, ny[2][0], y00)
    x01 = np.where(ym_nxp, nx[2][1], x01); y01 = np.where(ym_nxp, ny[2][1], y01)
    x10 = np.where(yp_nxm, nx[3][0], x10); y10 = np.where(yp_nxm, ny[3][0], y10)
    x11 = np.where(yp_nxp, nx[3][1], x11); y11 = np.where(yp_nxp, ny[3][1], y11)
    z00 = np.where(ym_nxm, nf[2], z00); z01 = np.where(ym_nxp, nf[2], z01)
    z10 = np.where(yp_nxm, nf[3], z10); z11 = np.where(yp_nxp, nf[3], z11)
    if linear_mask is not None:
        sf = np.where(linear_mask, sf, np.where(ugt(sf, F32(0.5)), F32(1), F32(0))).astype(F32)
        tf = np.where(linear_mask, tf, np.where(ugt(tf, F32(0.5)), F32(1), F32(0))).astype(F32)
    global LAST_OOB
    if LAST_OOB is None or len(LAST_OOB) != len(s): LAST_OOB = np.zeros(len(s), bool)
    def fetch(x, y, z):
        global LAST_OOB
        LAST_OOB = LAST_OOB | (x < 0) | (x > mx) | (y < 0) | (y > mx) | (z < 0) | (z > 5)
        return levelimg[np.clip(z, 0, 5), np.clip(y, 0, mx), np.clip(x, 0, mx)]
    n00, n01, n10, n11 = fetch(x00, y00, z00), fetch(x01, y01, z01), fetch(x10, y10, z10), fetch(x11, y11, z11)
    corner = fo[0] | fo[1]
    corner = (fo[0] | fo[1]) & (fo[2] | fo[3])
    if not OPT["corner_per_vector"]:             # (ablation) corner branch per pixel
        vec_ids = np.arange(len(s))
    vcorner = np.zeros(vec_ids.max() + 1, bool); np.logical_or.at(vcorner, vec_ids, corner)
    vcorner = vcorner[vec_ids]
    # corner branch
    wx0 = sub(F32(1), sf); wy0 = sub(F32(1), tf)
    w00 = mul(wx0, wy0); w01 = mul(sf, wy0); w10 = mul(wx0, tf); w11 = mul(sf, tf)
    c00 = fo[0] & fo[2]; c01 = fo[1] & fo[2]; c10 = fo[0] & fo[3]; c11 = fo[1] & fo[3]
    cw = np.where(c00, w00, F32(0)); cw = np.where(c01, w01, cw)
    cw = np.where(c10, w10, cw); cw = np.where(c11, w11, cw).astype(F32)
    cw = mul(cw, ONE_THIRD)
    w00 = np.where(c00, F32(0), add(w00, cw)).astype(F32)
    w01 = np.where(c01, F32(0), add(w01, cw)).astype(F32)
    w10 = np.where(c10, F32(0), add(w10, cw)).astype(F32)
    w11 = np.where(c11, F32(0), add(w11, cw)).astype(F32)
    if compare is None:
        W = lambda w: w[:, None]
        cc = mul(W(w00), n00)
        cc = add(mul(W(w01), n01), cc)
        cc = add(mul(W(w10), n10), cc)
        cc = add(mul(W(w11), n11), cc)
        sf2, tf2 = sf[:, None], tf[:, None]
        ll = lerp(tf2, lerp(sf2, n00, n01), lerp(sf2, n10, n11))
        return np.where(vcorner[:, None], cc, ll).astype(F32)
    else:
        m00, m01, m10, m11 = (compare(v[:, 0]) for v in (n00, n01, n10, n11))
        z = F32(0)
        cc = np.where(m00, w00, z)
        cc = add(np.where(m01, w01, z), cc)
        cc = add(np.where(m10, w10, z), cc)
        cc = add(np.where(m11, w11, z), cc)
        ll = masklerp2d(sf, tf, m00, m01, m10, m11)
        r = np.where(vcorner, cc, ll).astype(F32)
        return np.repeat(r[:, None], 4, 1)

def masklerp(w, m0, m1):
    w2 = sub(F32(1), w)
    return add(np.where(m1, w, F32(0)), np.where(m0, w2, F32(0)))

def masklerp2d(w0, w1, m00, m01, m10, m11):
    if OPT["shadow_lerp"] == "fma01":             # (ablation) ordinary float lerps of 0.0 / 1.0
        f = lambda m: np.where(m, F32(1), F32(0)).astype(F32)
        return lerp(w1, lerp(w0, f(m00), f(m01)), lerp(w0, f(m10), f(m11)))
    return lerp(w1, masklerp(w0, m00, m01), masklerp(w0, m10, m11))

def vector_ids(W, H):
    yy, xx = np.mgrid[0:H, 0:W]
    return ((yy // 2) * (W // 4) + (xx // 4)).ravel()

def lanes(A):
    H, W = A.shape[:2]
    return A.reshape(H // 2, 2, W // 2, 2, *A.shape[2:]).swapaxes(1, 2).reshape(H // 2, W // 2, 4, *A.shape[2:])
def unlanes(Q):
    qh, qw = Q.shape[:2]
    return Q.reshape(qh, qw, 2, 2, *Q.shape[3:]).swapaxes(1, 2).reshape(qh * 2, qw * 2, *Q.shape[3:])
def ddx(v, W, H):
    q = lanes(v.reshape(H, W))
    top = sub(q[..., 1], q[..., 0]); bot = sub(q[..., 3], q[..., 2])
    return unlanes(np.stack([top, top, bot, bot], -1)).ravel()
def ddy(v, W, H):
    q = lanes(v.reshape(H, W))
    left = sub(q[..., 2], q[..., 0]); right = sub(q[..., 3], q[..., 1])
    return unlanes(np.stack([left, right, left, right], -1)).ravel()

def cube_derivs(s, t, r, m, dx, dy):
    """derivative part of lp_build_cube_lookup (need_derivs). dx, dy: lists [ds, dt, dr]."""
    as_gt_at, ar_ge = m["as_gt_at"], m["ar_ge"]
    sel3 = lambda a, b, c: np.where(ar_ge, c, np.where(as_gt_at, a, b)).astype(F32)
    ma = m["ma"]; ima = m["ima"]; imahalf = m["imahalf"]
    sb = bits(ma) & SIGN
    out = {}
    for name, d in (("dx", dx), ("dy", dy)):
        mad = sel3(d[0], d[1], d[2])
        sx = fromb(sb ^ (bits(d[2]) ^ SIGN)); tx = fromb(bits(d[1]) ^ SIGN)
        sy = d[0]; ty = fromb(sb ^ bits(d[2]))
        sz = fromb(sb ^ bits(d[0])); tz = tx
        fsd = sel3(sx, sy, sz); ftd = sel3(tx, ty, tz)
        maddivma = mul(mad, ima)
        ds = mul(sub(fsd, mul(maddivma, m["fs"])), imahalf)
        dt = mul(sub(ftd, mul(maddivma, m["ft"])), imahalf)
        out[name] = (ds, dt)
    return out

def fast_log2(x):
    b = bits(x)
    e = ((b >> 23) & 255).astype(np.int64) - 128
    mnt = fromb((b & 0x7FFFFF) | 0x3F800000)
    return add(e.astype(F32), mnt)

def rho_derivs(d, Wb, Hb):
    """lp_build_rho derivs branch, no_rho_opt: per pixel rho^2, inf/nan -> 0."""
    (dsdx, dtdx), (dsdy, dtdy) = d["dx"], d["dy"]
    Wf, Hf = F32(Wb), F32(Hb)
    sq = lambda a: mul(a, a)
    rx = add(sq(mul(Wf, dsdx)), sq(mul(Hf, dtdx)))
    ry = add(sq(mul(Wf, dsdy)), sq(mul(Hf, dtdy)))
    rho = maxps(rx, ry)
    return np.where(np.isfinite(rho), rho, F32(0)).astype(F32)

# ====================================================================================================
# model.py
# ====================================================================================================

HALF = F32(0.5); ONE = F32(1.0); ZERO = F32(0.0)
MAX_FRACT = F32(1.0 - 2.0 ** -24)
RCP255 = F32(1.0 / 255.0)

def is_pot(n): return n > 0 and (n & (n - 1)) == 0

# ---------------- SoA wraps (lp_bld_sample_soa.c), as in sampling_soa.py
def mirror(u):
    c = mul(u, HALF); fr = sub(c, np.rint(daz(c)).astype(F32)); c = np.abs(add(fr, fr)).astype(F32)
    return maxps(c, ZERO)

def wrap_nearest(u, n, pot, mode):
    nf = F32(n)
    if mode == "repeat":
        if pot: return fptosi(floor(mul(u, nf))) & I32(n - 1), None
        f = minps(sub(u, floor(u)), MAX_FRACT)
        return fptosi(mul(f, nf)), None
    if mode == "clamp_edge":
        i = fptosi(mul(u, nf)); return np.clip(i, 0, n - 1).astype(I32), None
    if mode == "clamp_border":
        i = fptosi(floor(mul(u, nf))); return i, (i < 0) | (i >= n)
    raise ValueError(mode)

def wrap_linear(u, n, pot, mode):
    nf = F32(n); nm1 = I32(n - 1); b0 = b1 = None
    if mode == "repeat":
        if pot:
            x0, w = ifloor_fract(sub(mul(u, nf), HALF)); x1 = iadd(x0, 1) & nm1; x0 = x0 & nm1
        else:
            f = sub(u, floor(u)); c = sub(mul(f, nf), HALF); neg = ~(daz(c) >= 0)
            x0, w = ifloor_fract(c); x0 = np.where(neg, nm1, x0).astype(I32)
            x1 = np.where(x0 != nm1, iadd(x0, 1), I32(0)).astype(I32)
    elif mode == "clamp_edge":
        c = minps(mul(u, nf), nf); c = maxps(sub(c, HALF), ZERO)
        x0, w = ifloor_fract(c); x1 = np.minimum(iadd(x0, 1), nm1).astype(I32)
    elif mode == "clamp_border":
        x0, w = ifloor_fract(sub(mul(u, nf), HALF)); x1 = iadd(x0, 1)
        b0 = (x0 < 0) | (x0 >= n); b1 = (x1 < 0) | (x1 >= n)
    else: raise ValueError(mode)
    return x0, x1, w, b0, b1

def _or(*ms):
    r = None
    for m in ms:
        if m is not None: r = m if r is None else (r | m)
    return r

# ---------------- AoS (lp_bld_sample_aos.c), as in sampling_aos.py
def aos_nearest_index(s, size, wrap, pot):
    sc = mul(s, F32(size)); i = fptosi(floor(sc))
    if wrap == "repeat":
        if pot: return (i & np.int32(size - 1)).astype(np.int64)
        f = sub(s, floor(s)); f = np.where(np.isnan(f), MAX_FRACT, np.minimum(f, MAX_FRACT)).astype(F32)
        return fptosi(mul(f, F32(size))).astype(np.int64)
    return np.clip(i.astype(np.int64), 0, size - 1)

def aos_linear_index(s, size, wrap, pot):
    if wrap == "repeat" and not pot:
        f = sub(s, floor(s)); f = mul(f, F32(size)); f = mul(f, F32(256))
        u = iadd(cvtps2dq(f), -128); w = (u & 255).astype(np.int64); i0 = (u >> 8).astype(np.int64)
        i0 = np.where(i0 < 0, size - 1, i0); i0 = np.minimum(i0, size - 1)
        return i0, np.where(i0 != size - 1, i0 + 1, 0), w
    u = iadd(cvtps2dq(mul(s, F32(size * 256))), -128)
    w = (u & 255).astype(np.int64); i0 = (u >> 8).astype(np.int64)
    if wrap == "repeat":
        i0 = i0 & (size - 1); return i0, np.where(i0 != size - 1, i0 + 1, 0), w
    lm = i0 >= 0; um = i0 < size - 1
    c0 = np.where(lm, i0, 0); c0 = np.where(um, c0, size - 1)
    return c0, np.where(lm & um, c0 + 1, c0), w

def lerp8(w, v0, v1):
    d = v1.astype(np.int64) - v0.astype(np.int64)
    t = (w * (d * 128) + 0x4000) >> 15
    return (v0.astype(np.int64) + (t & 0xFF)) & 0xFF

# ---------------- helpers
def any_vec(mask, vid):
    g = np.zeros(vid.max() + 1, bool); np.logical_or.at(g, vid, mask); return g[vid]

def quad_ids(W, H):
    yy, xx = np.mgrid[0:H, 0:W]; return ((yy // 2) * (W // 2) + (xx // 2)).ravel()

def quad_tl(v, W, H):
    """broadcast the quad's lane-0 (even x, even y) value to its 4 pixels"""
    q = lanes(np.asarray(v).reshape(H, W, *np.shape(v)[1:]))
    t = q[:, :, 0]
    return unlanes(np.stack([t] * 4, 2)).reshape(np.shape(v))

class Tex:
    def __init__(self, target, levels, dtype, comps, bytes_levels=None, depth=False):
        self.target, self.levels, self.dtype, self.comps = target, levels, dtype, comps
        self.bytes_levels = bytes_levels
        self.depth = depth
        z, h, w = levels[0].shape[:3]
        self.w0, self.h0, self.z0 = w, h, z
    @property
    def nlev(self): return len(self.levels)

def view_swizzle(tex, res):
    res = res.copy()
    for ch in range(tex.comps, 4):
        res[:, ch] = 1 if ch == 3 else 0
    return res

# ---------------- per-level image samplers; return (color, corner_flag or None)
def img_nearest(tex, smp, k, co, aos=False):
    lv = tex.levels[k]; Z, h, w = lv.shape[:3]
    tg = tex.target
    if aos and tex.bytes_levels is not None:
        bl = tex.bytes_levels[k]
        x = aos_nearest_index(co["s"], w, smp["wrap"][0], is_pot(tex.w0))
        y = aos_nearest_index(co["t"], h, smp["wrap"][1], is_pot(tex.h0))
        if tg == "3d": z = aos_nearest_index(co["r"], Z, smp["wrap"][2], is_pot(tex.z0))
        else: z = co["layer"]
        return ("bytes", bl[np.clip(z, 0, Z - 1), y, x]), None
    x, bx = wrap_nearest(co["s"], w, is_pot(tex.w0), smp["wrap"][0])
    y, by = wrap_nearest(co["t"], h, is_pot(tex.h0), smp["wrap"][1])
    bz = None
    if tg == "3d": z, bz = wrap_nearest(co["r"], Z, is_pot(tex.z0), smp["wrap"][2])
    else: z = co["layer"]
    bm = _or(bx, by, bz)
    t = lv[np.clip(z, 0, Z - 1), np.clip(y, 0, h - 1), np.clip(x, 0, w - 1)]
    if bm is not None:
        t = np.where(bm[:, None], smp["border_v"][None, :], t)
    if smp.get("compare") is not None:
        m = smp["compare"](co["ref"], t[:, 0])
        t = np.repeat(np.where(m, ONE, ZERO)[:, None], 4, 1).astype(F32)
    return ("float", t), None

def img_linear(tex, smp, k, co, vid, linear_mask=None, aos=False):
    lv = tex.levels[k]; Z, h, w = lv.shape[:3]
    tg = tex.target
    if tg == "cube" and smp.get("seamless", True) and OPT["seamless_model"]:
        # returns both branches + corner flags; caller picks per vector
        res = seamless_linear(lv, co["face"], co["s"], co["t"], np.zeros(len(co["s"]), int), linear_mask=linear_mask,
                                compare=None if smp.get("compare") is None else (lambda tx: smp["compare"](co["ref"], tx)))
        plain = seamless_linear(lv, co["face"], co["s"], co["t"], np.arange(len(co["s"])), linear_mask=linear_mask,
                                  compare=None if smp.get("compare") is None else (lambda tx: smp["compare"](co["ref"], tx)))
        c0 = sub(mul(maxps(co["s"], ZERO), F32(w)), HALF); x0, _ = ifloor_fract(c0)
        c1 = sub(mul(maxps(co["t"], ZERO), F32(w)), HALF); y0, _ = ifloor_fract(c1)
        cor = ((x0 < 0) | (iadd(x0, 1) > w - 1)) & ((y0 < 0) | (iadd(y0, 1) > w - 1))
        return ("float2", (res, plain)), cor
    if aos and tex.bytes_levels is not None:
        bl = tex.bytes_levels[k]
        x0, x1, ws = aos_linear_index(co["s"], w, smp["wrap"][0], is_pot(tex.w0))
        y0, y1, wt = aos_linear_index(co["t"], h, smp["wrap"][1], is_pot(tex.h0))
        ws, wt = ws[:, None], wt[:, None]
        def sl(z):
            z = np.clip(z, 0, Z - 1)
            return lerp8(wt, lerp8(ws, bl[z, y0, x0], bl[z, y0, x1]), lerp8(ws, bl[z, y1, x0], bl[z, y1, x1]))
        if tg == "3d":
            z0, z1, wr = aos_linear_index(co["r"], Z, smp["wrap"][2], is_pot(tex.z0))
            return ("bytes", lerp8(wr[:, None], sl(z0), sl(z1))), None
        return ("bytes", sl(co["layer"])), None
    x0, x1, fs, bx0, bx1 = wrap_linear(co["s"], w, is_pot(tex.w0), smp["wrap"][0])
    y0, y1, ft, by0, by1 = wrap_linear(co["t"], h, is_pot(tex.h0), smp["wrap"][1])
    if tg == "3d":
        z0, z1, fr, bz0, bz1 = wrap_linear(co["r"], Z, is_pot(tex.z0), smp["wrap"][2])
    else:
        z0 = z1 = co["layer"]; fr = None; bz0 = bz1 = None
    if linear_mask is not None:
        wh = lambda f: np.where(linear_mask, f, np.where(ugt(f, HALF), ONE, ZERO)).astype(F32)
        fs, ft = wh(fs), wh(ft)
        if fr is not None: fr = wh(fr)
    def fetch(x, y, z, bm):
        t = lv[np.clip(z, 0, Z - 1), np.clip(y, 0, h - 1), np.clip(x, 0, w - 1)]
        if bm is not None: t = np.where(bm[:, None], smp["border_v"][None, :], t)
        return t
    def slice2d(z, bz):
        t00 = fetch(x0, y0, z, _or(bx0, by0, bz)); t01 = fetch(x1, y0, z, _or(bx1, by0, bz))
        t10 = fetch(x0, y1, z, _or(bx0, by1, bz)); t11 = fetch(x1, y1, z, _or(bx1, by1, bz))
        if smp.get("compare") is not None:
            cm = lambda tt: smp["compare"](co["ref"], tt[:, 0])
            r = masklerp2d(fs, ft, cm(t00), cm(t01), cm(t10), cm(t11))
            return np.repeat(r[:, None], 4, 1).astype(F32)
        a, b = fs[:, None], ft[:, None]
        return lerp(b, lerp(a, t00, t01), lerp(a, t10, t11))
    c0 = slice2d(z0, bz0)
    if tg == "3d":
        c1 = slice2d(z1, bz1)
        c0 = lerp(fr[:, None], c0, c1)
    return ("float", c0), None

def ilog2_sqrt(x):
    return ((((bits(x) >> 23) & 255).astype(np.int64) - 126) >> 1)

def rho_implicit(tex, s, t, r, W, H, Wb, Hb, Db):
    """lp_build_rho, no derivs, no_rho_opt: per quad from lane 0 (TL) differences."""
    def pk(v):
        q = lanes(np.asarray(v, F32).reshape(H, W))
        return sub(q[..., 1], q[..., 0]), sub(q[..., 2], q[..., 0])
    dsdx, dsdy = pk(s); dtdx, dtdy = pk(t)
    sq = lambda a, n: (lambda b: mul(b, b))(mul(a, F32(n)))
    rx = add(sq(dsdx, Wb), sq(dtdx, Hb)); ry = add(sq(dsdy, Wb), sq(dtdy, Hb))
    if tex.target == "3d" and OPT["rho3d_r"]:
        q = lanes(np.asarray(r, F32).reshape(H, W))
        drdx = sub(q[..., 1], q[..., 0]); drdy_neg = sub(q[..., 0], q[..., 2])
        rx = add(rx, sq(drdx, Db)); ry = add(ry, sq(drdy_neg, Db))
    rho = maxps(rx, ry)
    return unlanes(np.stack([rho] * 4, 2)).ravel()

def rho_from_derivs(tex, dsdx, dtdx, drdx, dsdy, dtdy, drdy, Wb, Hb, Db):
    sq = lambda a, n: (lambda b: mul(b, b))(mul(F32(n), a))
    rx = add(sq(dsdx, Wb), sq(dtdx, Hb)); ry = add(sq(dsdy, Wb), sq(dtdy, Hb))
    if tex.target == "3d" and OPT["rho3d_r"]:
        rx = add(rx, sq(drdx, Db)); ry = add(ry, sq(drdy, Db))
    rho = maxps(rx, ry)
    return np.where(np.isfinite(rho), rho, ZERO).astype(F32)

def quantize_lod_bias(b):
    b = min(max(b, -16.0), 16.0)
    return float(F32(np.sign(b) * np.floor(abs(b) * 256 + 0.5) / 256))

def sample(tex, smp, P, op="tex", W=64, H=64, lod=None, bias=None, dPdx=None, dPdy=None, ref=None, opts=None):
    """P: (n, 3) coords (s, t, r). Returns (n, 4) float32 as the shader sees it."""
    opts = opts or {}
    n = W * H
    vid = vector_ids(W, H)
    mn, mg, mip = smp["min"], smp["mag"], smp["mip"]
    tg = tex.target
    first = smp.get("base", 0)
    last = min(smp.get("max_level", 1000), tex.nlev - 1)
    level_zero_only = tex.nlev == 1
    max_lod = smp.get("max_lod", 1000.0); min_lod = max(smp.get("min_lod", -1000.0), 0.0)
    if level_zero_only and max_lod > 0:
        mip = "none"
    lod_equal = (min_lod == max_lod) and (mip != "none" or mn != mg)
    apply_min = (not lod_equal) and min_lod > 0
    apply_max = (not lod_equal) and max_lod < 15
    sbias = quantize_lod_bias(smp.get("lod_bias", 0.0))
    wrap = list(smp.get("wrap", ("repeat", "repeat", "repeat")))
    if tg == "cube": wrap[0] = wrap[1] = "clamp_edge"
    smp = dict(smp, wrap=wrap)
    explicit = op == "txl"; has_bias = op == "txb"; has_derivs = op == "txd"
    if mip != "none" and tg == "cube":
        per = "pixel"
    elif explicit or has_bias or has_derivs:
        per = "pixel" if (mip != "none" or mn != mg) else "one"
    else:
        per = "quad" if (mip != "none" or mn != mg) else "one"
    simple = lambda w: w in ("repeat", "clamp_edge")
    use_aos = (tex.dtype == "f1" and smp.get("compare") is None and simple(wrap[0]) and simple(wrap[1])
               and (tg != "3d" or simple(wrap[2])) and (per != "pixel" or mn == mg)
               and not (tg == "cube" and smp.get("seamless", True) and "linear" in (mn, mg)
                        and not OPT["cube_aos_linear"]))
    if opts.get("force_soa"): use_aos = False
    s, t, r = (np.asarray(P[:, i], F32) for i in range(3))
    co = {}
    derivs = None
    cube_quad_rho = False
    if tg == "cube":
        need_derivs = (mn != mg or mip != "none") and not lod_equal and not explicit
        m = cube_lookup(s, t, r, need_derivs)
        co.update(s=m["s"], t=m["t"], face=m["face"], layer=m["face"])
        if need_derivs and OPT["cube_lod"] == "quad_face_coords" and not has_derivs:
            cube_quad_rho = True                     # (ablation) 2D rho from the quad's projected face coords
        elif need_derivs:
            if has_derivs:
                dx = [np.asarray(dPdx[:, i], F32) for i in range(3)]; dy = [np.asarray(dPdy[:, i], F32) for i in range(3)]
            else:
                dx = [ddx(v, W, H) for v in (s, t, r)]; dy = [ddy(v, W, H) for v in (s, t, r)]
            d = cube_derivs(s, t, r, m, dx, dy)
            derivs = (d["dx"][0], d["dx"][1], None, d["dy"][0], d["dy"][1], None)
    else:
        co.update(s=s, t=t, r=r)
        if tg == "2darray":
            if OPT["layer_round"] == "floor_half":       # (ablation) floor(r + 0.5)
                co["layer"] = np.clip(fptosi(floor(add(r, HALF))), 0, tex.z0 - 1)
            else:
                co["layer"] = np.clip(cvtps2dq(r), 0, tex.z0 - 1)
        else:
            co["layer"] = np.zeros(n, np.int64)
        if has_derivs:
            derivs = (np.asarray(dPdx[:, 0], F32), np.asarray(dPdx[:, 1], F32), np.asarray(dPdx[:, 2], F32),
                      np.asarray(dPdy[:, 0], F32), np.asarray(dPdy[:, 1], F32), np.asarray(dPdy[:, 2], F32))
    if smp.get("compare") is not None:
        rf = np.asarray(ref, F32)
        if tex.depth and not smp.get("float_depth") and OPT["ref_clamp"]:
            rf = maxps(minps(rf, ONE), ZERO)
        co["ref"] = rf
    # ---- LOD
    Wb, Hb, Db = max(1, tex.w0 >> first), max(1, tex.h0 >> first), max(1, tex.z0 >> first)
    zi = np.zeros(n, np.int64)
    fp = np.zeros(n, F32); pos = np.zeros(n, bool); ipart = zi.copy(); done = False
    if mn != mg or mip != "none":
        if lod_equal:
            lod = np.full(n, F32(min_lod), F32)
        elif explicit:
            lod = np.asarray(lod, F32)
            if per == "quad": lod = quad_tl(lod, W, H)
        else:
            if cube_quad_rho:
                rho = rho_implicit(tex, co["s"], co["t"], None, W, H, Wb, Hb, Db)
            elif derivs is not None:
                rho = rho_from_derivs(tex, *derivs, Wb, Hb, Db)
                if per == "quad": rho = quad_tl(rho, W, H)
            else:
                rho = rho_implicit(tex, s, t, r, W, H, Wb, Hb, Db)
            if (not has_bias and sbias == 0 and not apply_max and not apply_min and mip in ("none", "nearest")):
                ipart = ilog2_sqrt(rho); pos = ugt(rho, ONE); done = True
            else:
                lod = mul(fast_log2(rho), HALF)
                if has_bias:
                    b = np.asarray(bias, F32)
                    if per == "quad": b = quad_tl(b, W, H)
                    lod = add(lod, b)
        if not done:
            if sbias != 0: lod = add(lod, F32(sbias))
            if apply_max: lod = minps(lod, F32(max_lod))
            if apply_min: lod = maxps(lod, F32(min_lod))
            pos = ugt(lod, ZERO)
            if mip == "linear":
                ip, fp = ifloor_fract(lod); ipart = ip.astype(np.int64)
            elif mip == "nearest":
                ipart = cvtps2dq(lod).astype(np.int64)
    if mip == "none":
        l0 = l1 = zi + first
    elif mip == "nearest":
        l0 = l1 = np.clip(ipart + first, first, last)
    else:
        l0 = ipart + first; l1 = l0 + 1
        lo = l0 < first; l0 = np.where(lo, first, l0); l1 = np.where(lo, first, l1); fp = np.where(lo, ZERO, fp)
        hi = l0 >= last; l0 = np.where(hi, last, l0); l1 = np.where(hi, last, l1); fp = np.where(hi, ZERO, fp).astype(F32)
    # ---- filtering
    def img(filt, lv, lmask=None, aos=False):
        out = None; outc = None; cfl = np.zeros(n, bool); kind = None
        for k in np.unique(lv):
            sel = lv == k
            if filt == "nearest":
                (kind, val), cor = img_nearest(tex, smp, int(k), co, aos=aos)
            else:
                (kind, val), cor = img_linear(tex, smp, int(k), co, vid, linear_mask=lmask, aos=aos)
            if kind == "float2":
                vc, vp = val
                if out is None: out = np.zeros_like(vp); outc = np.zeros_like(vc)
                out[sel] = vp[sel]; outc[sel] = vc[sel]; cfl[sel] = cor[sel]
            else:
                if out is None: out = np.zeros_like(val)
                out[sel] = val[sel]
        if kind == "float2":
            out = np.where(any_vec(cfl, vid)[:, None], outc, out).astype(F32)
        return out
    if use_aos:
        def aos_mip(filt, with_mip):
            c0 = img(filt, l0, aos=True)
            if with_mip and mip == "linear":
                c1 = img(filt, l1, aos=True)
                w8 = (fptosi(mul(fp, F32(256))).astype(np.int64))
                w8 = np.maximum(w8, 0) & 255
                c0 = lerp8(w8[:, None], c0, c1)
            return c0
        if mn == mg:
            c = aos_mip(mn, True)
        else:
            # 4-wide split: per quad, lod_positive of element 0
            qpos = quad_tl(pos, W, H)
            c = np.where(qpos[:, None], aos_mip(mn, True), img(mg, l0, aos=True))
        res = mul(c.astype(F32), RCP255)
        return view_swizzle(tex, res)
    def mip_lerp(c0, lv1, filt, lmask, need):
        if mip != "linear" and not (lmask is not None and mip == "linear"):
            return c0
        c1 = img(filt, lv1, lmask)
        w = maxps(fp, ZERO)[:, None]
        return np.where(need[:, None], lerp(w, c0, c1), c0).astype(F32)
    if mn == mg:
        c = img(mn, l0)
        if mip == "linear":
            c = mip_lerp(c, l1, mn, None, any_vec(ugt(fp, ZERO), vid))
    else:
        if mn == "linear":
            lmask = pos; mfn = "none"
        else:
            lmask = ~pos; mfn = mip
        need_lin = any_vec(lmask, vid)
        cb = img("linear", l0, lmask)
        if mip == "linear":
            cb = mip_lerp(cb, l1, "linear", lmask, any_vec(pos, vid))
        cn = img("nearest", l0)
        if mfn == "linear":
            c1 = img("nearest", l1)
            need = any_vec(ugt(fp, ZERO), vid)
            cn = np.where(need[:, None], lerp(maxps(fp, ZERO)[:, None], cn, c1), cn).astype(F32)
        c = np.where(need_lin[:, None], cb, cn).astype(F32)
    return view_swizzle(tex, c)

# ====================================================================================================
# mipgen.py
# ====================================================================================================
f32 = np.float32
def tri_setup(W, H, P, vals):
    h = lambda n: f32(n / 2)
    win = [(fma(f32(p[0]), h(W), h(W)), fma(f32(p[1]), h(H), h(H))) for p in P]
    fx = [(int(np.rint(f32(f32(x - f32(0.5)) * f32(256)))), int(np.rint(f32(f32(y - f32(0.5)) * f32(256))))) for x, y in win]
    (x0, y0), (x1, y1), (x2, y2) = fx
    area = (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1)
    if area == 0: return None
    order = [0, 1, 2] if area > 0 else [1, 0, 2]
    v = [fx[i] for i in order]; wv = [win[i] for i in order]; cv = [vals[i] for i in order]
    edges = []
    for i in range(3):
        xi, yi = v[i]; xj, yj = v[(i + 1) % 3]
        dcdx = yi - yj; dcdy = xi - xj; c = dcdx * xi - dcdy * yi
        if dcdx < 0 or (dcdx == 0 and dcdy > 0): c += 1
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
    a0p, dadx, dady = plane
    return fma(dady, f32(py), fma(dadx, f32(px), a0p))
_bt = {}
def blit_texcoords(dw, dh):
    if (dw, dh) in _bt: return _bt[(dw, dh)]
    ndc = lambda v, n: f32(f32(f32(v) / f32(n)) * f32(2.0)) - f32(1.0)
    V = [(ndc(0, dw), ndc(0, dh), 0.0, 0.0), (ndc(dw, dw), ndc(0, dh), 1.0, 0.0),
         (ndc(dw, dw), ndc(dh, dh), 1.0, 1.0), (ndc(0, dw), ndc(dh, dh), 0.0, 1.0)]
    S = np.full((dh, dw), np.nan, f32); T = np.full((dh, dw), np.nan, f32)
    for tri in ((0, 1, 2), (0, 2, 3)):
        res = tri_setup(dw, dh, [V[i][:2] for i in tri], [V[i][2:] for i in tri])
        if res is None: continue
        edges, planes = res
        for y in range(dh):
            for x in range(dw):
                if covered(edges, x, y):
                    S[y, x] = interp(planes[0], x, y); T[y, x] = interp(planes[1], x, y)
    _bt[(dw, dh)] = (S, T)
    return S, T
def _aos_axis(s, n):
    u = np.rint((s * f32(n * 256)).astype(f32)).astype(np.int64) - 128
    i0 = u >> 8; w = u & 255
    return np.clip(i0, 0, n - 1), np.clip(i0 + 1, 0, n - 1), w
def _lerp8(w, a, b):
    return a + ((w * (b - a) + 128) >> 8)
def _soa_axis(s, n):
    c = (s * f32(n)).astype(f32); c = np.minimum(c, f32(n)); c = (c - f32(0.5)).astype(f32); c = np.maximum(c, f32(0))
    fl = np.floor(c); w = (c - fl).astype(f32); i0 = fl.astype(np.int64)
    return i0, np.minimum(i0 + 1, n - 1), w
def _flerp(w, a, b): return fma(w, (b - a).astype(f32), a)
def gen_level(src, dw, dh, dtype):
    """2D (one layer / face): src [h, w, c]."""
    S, T = blit_texcoords(dw, dh)
    sh, sw = src.shape[:2]
    if dtype == 'f1':
        Si = src.astype(np.int64)
        x0, x1, wx = _aos_axis(S, sw); y0, y1, wy = _aos_axis(T, sh)
        r0 = _lerp8(wx[..., None], Si[y0, x0], Si[y0, x1]); r1 = _lerp8(wx[..., None], Si[y1, x0], Si[y1, x1])
        return _lerp8(wy[..., None], r0, r1).astype(np.uint8)
    F = src.astype(f32)
    x0, x1, wx = _soa_axis(S, sw); y0, y1, wy = _soa_axis(T, sh)
    r0 = _flerp(wx[..., None], F[y0, x0], F[y0, x1]); r1 = _flerp(wx[..., None], F[y1, x0], F[y1, x1])
    return _flerp(wy[..., None], r0, r1)
def blit3d_r(src_depth, dst_depth):
    """u_blitter.c do_blits (3D): r per destination slice, C float arithmetic."""
    step = f32(f32(src_depth) / f32(dst_depth))
    off = f32(0.5 / dst_depth * src_depth)
    out = []
    for dz in range(dst_depth):
        src_z = f32(f32(f32(dz) * step) + off)
        layer = f32(f32(0) + src_z)
        out.append(f32(layer / f32(src_depth)))
    return out
def gen_level3d(src, dw, dh, dd, dtype):
    """src [d, h, w, c] -> [dd, dh, dw, c], trilinear CLAMP_TO_EDGE (AoS for f1, SoA for f4)."""
    S, T = blit_texcoords(dw, dh)
    sd, sh, sw = src.shape[:3]
    rs = blit3d_r(sd, dd)
    out = []
    for dz in range(dd):
        r = np.full(S.shape, rs[dz], f32)
        if dtype == 'f1':
            Si = src.astype(np.int64)
            x0, x1, wx = _aos_axis(S, sw); y0, y1, wy = _aos_axis(T, sh); z0, z1, wz = _aos_axis(r, sd)
            def sl(z):
                a = _lerp8(wx[..., None], Si[z, y0, x0], Si[z, y0, x1]); b = _lerp8(wx[..., None], Si[z, y1, x0], Si[z, y1, x1])
                return _lerp8(wy[..., None], a, b)
            out.append(_lerp8(wz[..., None], sl(z0), sl(z1)).astype(np.uint8))
        else:
            F = src.astype(f32)
            x0, x1, wx = _soa_axis(S, sw); y0, y1, wy = _soa_axis(T, sh); z0, z1, wz = _soa_axis(r, sd)
            def sl(z):
                a = _flerp(wx[..., None], F[z, y0, x0], F[z, y0, x1]); b = _flerp(wx[..., None], F[z, y1, x0], F[z, y1, x1])
                return _flerp(wy[..., None], a, b)
            out.append(_flerp(wz[..., None], sl(z0), sl(z1)))
    return np.stack(out)

# ====================================================================================================
# llvmpipe side (moderngl, headless EGL)
# ====================================================================================================
_ctx = None
_progs = {}
_gl = None
VS = "#version 330\nin vec2 pos;\nvoid main() { gl_Position = vec4(pos, 0.0, 1.0); }\n"
RW, RH = 64, 64          # render size: 4096 lookups per draw
NPIX = RW * RH


def context():
    global _ctx
    if _ctx is None:
        import moderngl
        _ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
        assert "llvmpipe" in _ctx.info["GL_RENDERER"], _ctx.info["GL_RENDERER"]
        _ctx.gc_mode = "auto"
    return _ctx


def gl():
    global _gl
    if _gl is None:
        for name in ("libGL.so.1", "libOpenGL.so.0"):
            try:
                _gl = ctypes.CDLL(name)
                break
            except OSError:
                pass
        _gl.glTexSubImage2D.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                        ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
        _gl.glTexSubImage3D.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                        ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_uint, ctypes.c_uint,
                                        ctypes.c_void_p]
        _gl.glGetTexImage.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
        _gl.glIsEnabled.restype = ctypes.c_ubyte
    return _gl


def render(samp_decl, body, coords_list, tex, sampler=None, out_dtype="f4", tex_unit=None):
    """One full-screen draw of RW x RH pixels; pixel i reads its inputs c0, c1, ... from RGBA32F
    textures with texelFetch. The sampler under test is 'tex' (on unit tex_unit if given: moderngl
    cannot set samplerCubeShadow / sampler2DArrayShadow uniforms, they stay 0)."""
    import moderngl
    c = context()
    decl = "".join(f"uniform sampler2D coords{i};\n" for i in range(len(coords_list)))
    fet = "".join(f"    vec4 c{i} = texelFetch(coords{i}, ivec2(gl_FragCoord.xy), 0);\n" for i in range(len(coords_list)))
    ov = {"f4": "vec4", "i4": "ivec4"}[out_dtype]
    fs = f"#version 330\n{decl}uniform {samp_decl} tex;\nout {ov} color;\nvoid main() {{\n{fet}    {body}\n}}\n"
    if fs not in _progs:
        prog = c.program(vertex_shader=VS, fragment_shader=fs)
        vbo = c.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], F32).tobytes())
        _progs[fs] = (prog, vbo, c.vertex_array(prog, [(vbo, "2f", "pos")]))
    prog, _, vao = _progs[fs]
    ctexs = []
    for i, co in enumerate(coords_list):
        t = c.texture((RW, RH), 4, np.ascontiguousarray(co, F32).tobytes(), dtype="f4")
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        cu = i if tex_unit is None else i + 1
        t.use(cu)
        prog[f"coords{i}"] = cu
        ctexs.append(t)
    u = len(coords_list) if tex_unit is None else tex_unit
    out = c.texture((RW, RH), 4, dtype=out_dtype)
    fbo = c.framebuffer([out])
    fbo.use()
    fbo.clear()
    tex.use(u)
    if sampler is not None:
        sampler.use(u)
    if u != 0:
        prog["tex"] = u
    vao.render(moderngl.TRIANGLE_STRIP)
    res = np.frombuffer(fbo.read(components=4, dtype=out_dtype), {"f4": F32, "i4": np.int32}[out_dtype])
    if sampler is not None:
        c.clear_samplers(u, u + 1)
    fbo.release(), out.release()
    for t in ctexs:
        t.release()
    return res.reshape(-1, 4).copy()


def nbad(got, exp, chans=4):
    g, e = got[:, :chans], exp[:, :chans]
    d = (g.view(np.uint32) != e.view(np.uint32)) & ~(np.isnan(g) & np.isnan(e))
    return int(d.any(1).sum())


GLF = {("nearest", "none"): 0x2600, ("linear", "none"): 0x2601, ("nearest", "nearest"): 0x2700,
       ("linear", "nearest"): 0x2701, ("nearest", "linear"): 0x2702, ("linear", "linear"): 0x2703}
FILTERS = [("nearest", "nearest", "none"), ("linear", "linear", "none"), ("linear", "nearest", "none"),
           ("nearest", "linear", "none"), ("linear", "linear", "linear"), ("nearest", "nearest", "nearest"),
           ("nearest", "nearest", "linear"), ("linear", "linear", "nearest"), ("linear", "nearest", "linear"),
           ("nearest", "linear", "linear"), ("linear", "nearest", "nearest"), ("nearest", "linear", "nearest")]
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-40, -1e-40, 1e30, -1e30, 3.0,
                    -3.0, 1e-30, 2.0 ** -126, 1e38, -1e38, 2.0 ** -127, 3e38], F32)
ENTRIES = []             # (tags, predict(), measured, chans) for the ablation table


def record(rows, group, tags, predict, got, chans=4):
    exp = predict()
    b = nbad(got, exp, chans)
    rows.setdefault(group, [0, 0, 0])
    r = rows[group]
    r[0] += 1
    r[1] += got.shape[0]
    r[2] += b
    ENTRIES.append((tags, predict, got, chans))
    return b


def upload_levels(tex, gltarget, faces, levels_raw, dt, comps, is3d=False):
    """Write every level with glTexSubImage (moderngl has no level argument for cubes/arrays/3D)."""
    lib = gl()
    fmt = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}[comps]
    typ = 0x1406 if dt == "f4" else 0x1401
    lib.glActiveTexture(0x84C0 + 31)
    lib.glBindTexture(gltarget, tex.glo)
    lib.glPixelStorei(0x0CF5, 1)
    for k, d in enumerate(levels_raw):
        if faces:
            for f in range(6):
                h, w = d.shape[1:3]
                lib.glTexSubImage2D(0x8515 + f, k, 0, 0, w, h, fmt, typ, np.ascontiguousarray(d[f]).tobytes())
        else:
            z, h, w = d.shape[:3]
            lib.glTexSubImage3D(gltarget, k, 0, 0, 0, w, h, z, fmt, typ, np.ascontiguousarray(d).tobytes())


def random_levels(rng, shapes, dt, comps):
    raw, lv, bl = [], [], []
    for (z, h, w) in shapes:
        if dt == "f4":
            d = rng.uniform(-4, 4, (z, h, w, comps)).astype(F32)
            img = np.zeros((z, h, w, 4), F32)
            img[..., 3] = 1
            img[..., :comps] = d
            b = None
        else:
            d = rng.integers(0, 256, (z, h, w, comps)).astype(np.uint8)
            b = np.zeros((z, h, w, 4), np.int64)
            b[..., 3] = 255
            b[..., :comps] = d
            img = mul(b.astype(F32), RCP255)
        raw.append(d), lv.append(img), bl.append(b)
    return raw, lv, bl


def make_cube(rng, N, dt, mipmapped, comps=4):
    c = context()
    L = int(np.floor(np.log2(N))) + 1 if mipmapped else 1
    tex = c.texture_cube((N, N), comps, None, dtype=dt)
    if mipmapped:
        tex.build_mipmaps()
    raw, lv, bl = random_levels(rng, [(6, max(1, N >> k), max(1, N >> k)) for k in range(L)], dt, comps)
    upload_levels(tex, 0x8513, True, raw, dt, comps)
    return tex, Tex("cube", lv, dt, comps, bytes_levels=bl if dt == "f1" else None)


def make_layered(rng, target, size, dt, mipmapped, comps=4):
    c = context()
    TW, TH, L = size
    if target == "2darray":
        tex, gt = c.texture_array(size, comps, None, dtype=dt), 0x8C1A
        nl = int(np.floor(np.log2(max(TW, TH)))) + 1 if mipmapped else 1
        shapes = [(L, max(1, TH >> k), max(1, TW >> k)) for k in range(nl)]
    else:
        tex, gt = c.texture3d(size, comps, None, dtype=dt), 0x806F
        nl = int(np.floor(np.log2(max(TW, TH, L)))) + 1 if mipmapped else 1
        shapes = [(max(1, L >> k), max(1, TH >> k), max(1, TW >> k)) for k in range(nl)]
    if mipmapped:
        tex.build_mipmaps()
    raw, lv, bl = random_levels(rng, shapes, dt, comps)
    upload_levels(tex, gt, False, raw, dt, comps)
    return tex, Tex(target, lv, dt, comps, bytes_levels=bl if dt == "f1" else None)


def cube_dirs(rng, n, N):
    """Random directions; half built from face coordinates at / near texel edges, face edges and
    corners; exact |x| = |y| = |z| ties; specials (NaN, Inf, 0, -0, denormals, huge)."""
    co = rng.uniform(-2, 2, (n, 3)).astype(F32)
    k = n // 8
    m = n // 2
    idx = rng.permutation(n)[:m]
    ma = rng.uniform(0.3, 3, m).astype(F32) * rng.choice([-1, 1], m)

    def fc():
        kind = rng.integers(0, 4, m)
        u = rng.uniform(0, 1, m)
        e = rng.integers(0, 2, m).astype(float)
        near = e + rng.uniform(-1, 1, m) / (2 * N)
        return np.where(kind == 0, u, np.where(kind == 1, np.clip(near, 0, 1),
                                                np.where(kind == 2, e, np.floor(u * 2 * N) / (2 * N))))
    u, v = fc(), fc()
    sc = ((2 * u - 1) * np.abs(ma)).astype(F32)
    tc = ((2 * v - 1) * np.abs(ma)).astype(F32)
    ax = rng.integers(0, 3, m)
    d = np.zeros((m, 3), F32)
    for a in range(3):
        sel = ax == a
        o = [b for b in range(3) if b != a]
        d[sel, a], d[sel, o[0]], d[sel, o[1]] = ma[sel], sc[sel], tc[sel]
    co[idx] = d
    idx = rng.integers(0, n, k)
    a = rng.integers(0, 3, k)
    b = (a + rng.integers(1, 3, k)) % 3
    co[idx, b] = co[idx, a] * rng.choice([-1, 1], k)
    idx = rng.integers(0, n, k // 2)
    co[idx, :] = np.abs(co[idx, 0:1]) * rng.choice([-1, 1], (k // 2, 3))
    idx = rng.integers(0, n, k // 2)
    co[idx, rng.integers(0, 3, k // 2)] = rng.choice(SPECIAL, k // 2)
    idx = rng.integers(0, n, k // 8)
    co[idx] = rng.choice(SPECIAL, (k // 8, 3))
    co[:8] = [[0, 0, 0], [-0.0, -0.0, -0.0], [0, 0, -0.0], [-0.0, 0, 0], [1e-40, 0, 0], [0, 1e-40, -1e-40],
              [np.inf, np.inf, np.inf], [-np.inf, np.inf, -np.inf]]
    return co


def smooth_dirs(rng, N, zbase=None):
    """Per 2x2 quad: base + i*gx + j*gy, so that implicit derivatives give meaningful LODs."""
    qh, qw = RH // 2, RW // 2
    base = rng.uniform(-1, 1, (qh, qw, 3))
    scale = 2.0 ** rng.uniform(-4, np.log2(N) + 2, (qh, qw, 1)) / N
    gx = rng.normal(0, 1, (qh, qw, 3)) * scale
    gy = rng.normal(0, 1, (qh, qw, 3)) * scale
    k = rng.random((qh, qw)) < 0.3
    b2 = np.sign(rng.uniform(-1, 1, (qh, qw, 3))) * np.where(rng.random((qh, qw, 3)) < 0.6, 1.0,
                                                              rng.uniform(-1, 1, (qh, qw, 3)))
    base = np.where(k[..., None], b2, base)
    d = np.zeros((RH, RW, 3))
    for j in range(2):
        for i in range(2):
            d[j::2, i::2] = base + i * gx + j * gy
    return d.reshape(-1, 3).astype(F32)


def drop_oob(mt, smp, P, rng, **kw):
    """A NaN minor coordinate can make |sc| > |ma| (e.g. t = NaN, |s| > |r| picks face Z with
    face coordinate s/r); LINEAR seamless filtering then reads outside the face (garbage or a
    segfault). Replace such directions before drawing (counted separately)."""
    global LAST_OOB
    dropped = 0
    for _ in range(4):
        LAST_OOB = np.zeros(len(P), bool)
        sample(mt, smp, P, W=RW, H=RH, **kw)
        oob = LAST_OOB
        if not oob.any():
            break
        dropped += int(oob.sum())
        P[oob] = rng.uniform(-1, 1, (oob.sum(), 3))
    LAST_OOB = None
    return dropped


BODY = {"tex": "color = texture(tex, c0.xyz);", "txl": "color = textureLod(tex, c0.xyz, c0.w);",
        "txb": "color = texture(tex, c0.xyz, c0.w);"}


def suite_cube_faces(rng, rows, quick):
    """Face selection and face coordinates: RGBA32F cube whose texels hold (face, x, y, 0); NEAREST."""
    import moderngl
    for N in ((1, 7, 16) if not quick else (7,)):
        data = np.zeros((6, N, N, 4), F32)
        for f in range(6):
            data[f, :, :, 0] = f
            data[f, :, :, 1] = np.arange(N)[None, :]
            data[f, :, :, 2] = np.arange(N)[:, None]
        tex = context().texture_cube((N, N), 4, data.tobytes(), dtype="f4")
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        mt = Tex("cube", [data], "f4", 4)
        for rep in range(2 if quick else 6):
            P = cube_dirs(rng, NPIX, N)
            c0 = np.zeros((NPIX, 4), F32)
            c0[:, :3] = P
            got = render("samplerCube", "color = texture(tex, c0.xyz);", [c0], tex)
            smp = dict(min="nearest", mag="nearest", mip="none")
            record(rows, "cube face selection + face coords (NEAREST, id texture)", {"cube"},
                   lambda mt=mt, smp=smp, P=P: sample(mt, smp, P, W=RW, H=RH), got)


def suite_cube(rng, rows, quick, seamless=True):
    group = "cube, seamless (moderngl default)" if seamless else "cube, GL_TEXTURE_CUBE_MAP_SEAMLESS disabled"
    if not seamless:
        context().disable_direct(0x884F)
    dropped = 0
    try:
        for N in ((8, 5, 16) if not quick else (8,)):
            for dt in ("f1", "f4"):
                for (mn, mg, mip) in (FILTERS if not quick else FILTERS[:7]):
                    tex, mt = make_cube(rng, N, dt, mip != "none")
                    tex.filter = (GLF[(mn, mip)], GLF[(mg, "none")])
                    for op in ("tex", "txl", "txb", "txd"):
                        P = smooth_dirs(rng, N) if rng.random() < 0.7 else cube_dirs(rng, NPIX, N)
                        if op == "txl":
                            extra = rng.uniform(-1.5, np.log2(N) + 1.5, NPIX).astype(F32)
                        else:
                            extra = rng.uniform(-2, 2, NPIX).astype(F32)
                        gx = (rng.normal(0, 1, (NPIX, 3)) * 2.0 ** rng.uniform(-4, 3, (NPIX, 1)) / N).astype(F32)
                        gy = (rng.normal(0, 1, (NPIX, 3)) * 2.0 ** rng.uniform(-4, 3, (NPIX, 1)) / N).astype(F32)
                        smp = dict(min=mn, mag=mg, mip=mip, seamless=seamless)
                        kw = dict(op=op, lod=extra, bias=extra, dPdx=gx, dPdy=gy)
                        dropped += drop_oob(mt, smp, P, rng, **kw)
                        c0 = np.zeros((NPIX, 4), F32)
                        c0[:, :3], c0[:, 3] = P, extra
                        if op == "txd":
                            c1 = np.zeros((NPIX, 4), F32)
                            c2 = np.zeros((NPIX, 4), F32)
                            c1[:, :3], c2[:, :3] = gx, gy
                            got = render("samplerCube", "color = textureGrad(tex, c0.xyz, c1.xyz, c2.xyz);",
                                         [c0, c1, c2], tex)
                        else:
                            got = render("samplerCube", BODY[op], [c0], tex)
                        tags = {"cube", "cube_lin" if "linear" in (mn, mg) else "cube_near",
                                ("seam_lin" if seamless else "noseam_lin") if "linear" in (mn, mg) else "x",
                                "cube_lod" if (mip != "none" or mn != mg) else "cube_nolod", "f1" if dt == "f1" else "f4"}
                        record(rows, group, tags,
                               lambda mt=mt, smp=smp, P=P, kw=kw: sample(mt, smp, P, W=RW, H=RH, **kw), got)
    finally:
        if not seamless:
            context().enable_direct(0x884F)
    rows.setdefault("  (directions replaced: NaN minor axis -> out-of-face reads)", [0, 0, 0])[1] += dropped


FUNCS = {"<=": lambda a, b: a <= b, "<": lambda a, b: a < b, ">=": lambda a, b: a >= b, ">": lambda a, b: a > b,
         "==": lambda a, b: a == b, "!=": lambda a, b: ~(a == b),
         "0": lambda a, b: np.zeros(np.shape(a), bool), "1": lambda a, b: np.ones(np.shape(a), bool)}
Z24_SCALE = F32(1.0 / 16777215.0)          # 0x33800001, lp_build_unsigned_norm_to_float(24)


def z24_upload(d):
    """_mesa_unpack_depth_span (main/pack.c), GL_FLOAT -> GL_UNSIGNED_INT with depthMax 0xffffff:
    CLAMP(d, 0, 1) (NaN passes), then (GLuint)(d * (GLfloat)0xffffff): a float32 multiply and a
    truncation; NaN -> 0."""
    d = np.asarray(d, F32)
    dc = np.where(d < 0, F32(0), np.where(d > 1, F32(1), d)).astype(F32)
    with np.errstate(all="ignore"):
        p = (dc * F32(16777215.0)).astype(F32)
        return np.where(np.isnan(p), 0, np.trunc(np.nan_to_num(p))).astype(np.int64)


def z24_texel(z):
    return (np.asarray(z).astype(F32) * Z24_SCALE).astype(F32)


def cmpfn(fn):
    return lambda a, b, f=FUNCS[fn]: f(daz(a), daz(b))


def suite_depth_values(rng, rows, quick):
    import moderngl
    c = context()
    TW = TH = 64
    n = TW * TH
    k = rng.integers(0, 2 ** 24, n)
    d = rng.uniform(-0.2, 1.2, n).astype(F32)
    sel = rng.random(n) < 0.3
    d[sel] = (k[sel] / 16777215.0).astype(F32)
    sel = rng.random(n) < 0.2
    d[sel] = ((k[sel] + 0.5) / 16777215.0).astype(F32)
    sel = rng.random(n) < 0.1
    d[sel] = np.nextafter(d[sel], rng.choice([-1, 1], sel.sum()).astype(F32) * np.inf)
    sp = np.array([np.nan, np.inf, -np.inf, 0, -0.0, 1, 1e-40, 1e-30, 0.99999994, 1.0000001, 5.96e-8, 2.98e-8], F32)
    d[:len(sp)] = sp
    tex = c.depth_texture((TW, TH), d.tobytes())
    tex.compare_func = ""
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    yy, xx = np.mgrid[0:TH, 0:TW]
    co = np.zeros((n, 4), F32)
    co[:, 0] = xx.ravel().astype(np.int32).view(F32)
    co[:, 1] = yy.ravel().astype(np.int32).view(F32)
    got = render("sampler2D", "color = texelFetch(tex, ivec2(floatBitsToInt(c0.x), floatBitsToInt(c0.y)), 0);",
                 [co], tex)

    def pred(d=d):
        z = z24_upload(d) if OPT.get("z24_upload", "trunc") == "trunc" else \
            np.where(np.isnan(d), 0, np.rint(np.nan_to_num(np.clip(d, 0, 1) * F32(16777215)))).astype(np.int64)
        v = z24_texel(z) if OPT.get("z24_decode", "mul") == "mul" else (z / 16777215.0).astype(F32)
        out = np.zeros((len(d), 4), F32)
        out[:, 0] = v
        out[:, 3] = 1
        return out
    record(rows, "depth_texture: float32 upload -> Z24 -> shader float (texelFetch)", {"z24"}, pred, got)
    rb = np.frombuffer(tex.read(), F32).copy()
    exp = (z24_upload(d) / 16777215.0).astype(F32)
    r = rows.setdefault("depth_texture.read(): z24 / 16777215.0 in double, to float32", [0, 0, 0])
    r[0] += 1
    r[1] += n
    r[2] += int((rb.view(np.uint32) != exp.view(np.uint32)).sum())


def suite_shadow2d(rng, rows, quick):
    import moderngl
    c = context()
    n = NPIX
    for (TW, TH) in (((8, 8), (5, 3), (16, 16), (1, 1)) if not quick else ((5, 3),)):
        d = rng.uniform(0, 1, TW * TH).astype(F32)
        d[rng.random(TW * TH) < 0.3] = rng.choice([0, 1, 0.5], 1)[0]
        tex = c.depth_texture((TW, TH), d.tobytes())
        zf = z24_texel(z24_upload(d))
        img = np.zeros((1, TH, TW, 4), F32)
        img[0, ..., 0] = zf.reshape(TH, TW)
        img[..., 3] = 1
        mt = Tex("2d", [img], "z24", 1, depth=True)
        for filt in ("nearest", "linear"):
            for rep in (True, False):
                tex.filter = ({"nearest": moderngl.NEAREST, "linear": moderngl.LINEAR}[filt],) * 2
                tex.repeat_x = tex.repeat_y = rep
                wr = "repeat" if rep else "clamp_edge"
                for fn in (FUNCS if not quick else ("<=", "<", "!=")):
                    tex.compare_func = fn
                    for op in ("tex", "proj", "txl"):
                        s = rng.uniform(-0.5, 1.5, n).astype(F32)
                        t = rng.uniform(-0.5, 1.5, n).astype(F32)
                        sel = rng.random(n) < 0.3
                        s[sel] = (rng.integers(-2, 2 * TW + 2, sel.sum()) / (2 * TW)).astype(F32)
                        sel = rng.random(n) < 0.3
                        t[sel] = (rng.integers(-2, 2 * TH + 2, sel.sum()) / (2 * TH)).astype(F32)
                        ref = rng.uniform(-0.2, 1.2, n).astype(F32)
                        sel = rng.random(n) < 0.5
                        ref[sel] = rng.choice(zf, sel.sum())
                        sel = rng.random(n) < 0.2
                        ref[sel] = np.nextafter(ref[sel], rng.choice([-1, 1], sel.sum()).astype(F32) * np.inf)
                        spc = np.array([np.nan, np.inf, -np.inf, 0, -0.0, 1, 1e-40, 2.0, -1.0], F32)
                        sel = rng.random(n) < 0.05
                        ref[sel] = rng.choice(spc, sel.sum())
                        sel = rng.random(n) < 0.03
                        s[sel] = rng.choice(spc, sel.sum())
                        q = np.where(rng.random(n) < 0.5, F32(1), rng.uniform(0.5, 2, n)).astype(F32)
                        q[:8] = [0, -0.0, np.inf, np.nan, -1, 1e-40, 3, 0.1]
                        extra = rng.uniform(-2, 2, n).astype(F32)
                        if op == "proj":
                            co = np.stack([s, t, ref, q], 1)
                            body = "color = vec4(textureProj(tex, c0), 0, 0, 1);"
                        elif op == "tex":
                            co = np.stack([s, t, ref, extra], 1)
                            body = "color = vec4(texture(tex, c0.xyz), 0, 0, 1);"
                        else:
                            co = np.stack([s, t, ref, extra], 1)
                            body = "color = vec4(textureLod(tex, c0.xyz, c0.w), 0, 0, 1);"
                        got = render("sampler2DShadow", body, [co], tex)
                        smp = dict(min=filt, mag=filt, mip="none", wrap=(wr, wr, wr), compare=cmpfn(fn))

                        def pred(mt=mt, smp=smp, s=s, t=t, ref=ref, q=q, op=op):
                            if op == "proj":
                                if OPT["proj"] == "rcp_mul":      # nir_lower_tex project_src: x * frcp(q)
                                    iq = div(F32(1), q)
                                    s2, t2, r2 = mul(s, iq), mul(t, iq), mul(ref, iq)
                                else:                             # (ablation) x / q
                                    s2, t2, r2 = div(s, q), div(t, q), div(ref, q)
                            else:
                                s2, t2, r2 = s, t, ref
                            P = np.stack([s2, t2, np.zeros(len(s), F32)], 1)
                            return sample(mt, smp, P, W=RW, H=RH, ref=r2)
                        record(rows, "sampler2DShadow, depth_texture (Z24): 8 funcs x NEAREST/LINEAR x REPEAT/CLAMP x tex/proj/lod", {"shadow", "proj" if op == "proj" else "noproj",
                                                                   "shadow_lin" if filt == "linear" else "shadow_near"},
                               pred, got, chans=1)
        # plain sampler2D on the same depth texture
        tex.compare_func = ""
        for filt in ("nearest", "linear"):
            tex.filter = ({"nearest": moderngl.NEAREST, "linear": moderngl.LINEAR}[filt],) * 2
            P = np.stack([rng.uniform(-0.5, 1.5, n), rng.uniform(-0.5, 1.5, n), np.zeros(n)], 1).astype(F32)
            got = render("sampler2D", "color = texture(tex, c0.xy);", [P.repeat(1, 0).astype(F32)[:, [0, 1, 2, 2]]], tex)
            smp = dict(min=filt, mag=filt, mip="none", wrap=("clamp_edge",) * 3)
            record(rows, "sampler2D (no compare) on depth_texture: (d, 0, 0, 1)", {"z24"},
                   lambda mt=mt, smp=smp, P=P: sample(mt, smp, P, W=RW, H=RH), got)


def suite_shadow_cube(rng, rows, quick):
    import moderngl
    c = context()
    for N in ((1, 3, 8) if not quick else (3,)):
        d = rng.uniform(0, 1, (6, N, N)).astype(F32)
        tex = c.depth_texture_cube((N, N), d.tobytes())
        zf = z24_texel(z24_upload(d))
        img = np.zeros((6, N, N, 4), F32)
        img[..., 0] = zf
        img[..., 3] = 1
        mt = Tex("cube", [img], "z24", 1, depth=True)
        for filt in ("linear", "nearest"):
            tex.filter = ({"nearest": moderngl.NEAREST, "linear": moderngl.LINEAR}[filt],) * 2
            for fn in (list(FUNCS) if not quick else ["<=", ">"]):
                tex.compare_func = fn
                P = cube_dirs(rng, NPIX, N)
                ref = rng.uniform(-0.1, 1.1, NPIX).astype(F32)
                sel = rng.random(NPIX) < 0.5
                ref[sel] = rng.choice(zf.ravel(), sel.sum())
                ref[rng.random(NPIX) < 0.02] = np.nan
                smp = dict(min=filt, mag=filt, mip="none", compare=cmpfn(fn))
                drop_oob(mt, smp, P, rng, ref=ref)
                co = np.zeros((NPIX, 4), F32)
                co[:, :3], co[:, 3] = P, ref
                got = render("samplerCubeShadow", "color = vec4(texture(tex, c0), 0, 0, 1);", [co], tex, tex_unit=0)
                record(rows, "samplerCubeShadow on depth_texture_cube (seamless, corners)",
                       {"shadow", "cube", "cube_lin" if filt == "linear" else "cube_near", "noproj",
                        "seam_lin" if filt == "linear" else "x",
                        "shadow_lin" if filt == "linear" else "shadow_near"},
                       lambda mt=mt, smp=smp, P=P, ref=ref: sample(mt, smp, P, W=RW, H=RH, ref=ref), got, chans=1)


def layered_coords(rng, TW, TH, L, smooth):
    n = NPIX
    if smooth:
        qh, qw = RH // 2, RW // 2
        base = rng.uniform(-1, 2, (qh, qw, 3))
        base[..., 2] = rng.uniform(-1, L + 1, (qh, qw))
        sc = (2.0 ** rng.uniform(-4, np.log2(max(TW, TH)) + 2, (qh, qw, 1))) / np.array([TW, TH, L])
        gx = rng.normal(0, 1, (qh, qw, 3)) * sc
        gy = rng.normal(0, 1, (qh, qw, 3)) * sc
        d = np.zeros((RH, RW, 3))
        for j in range(2):
            for i in range(2):
                d[j::2, i::2] = base + i * gx + j * gy
        return d.reshape(-1, 3).astype(F32)
    sp = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-40, 1e30, -1e30, 3e9, -3e9,
                   2.5, 1.5, 0.49999997, 0.50000006], F32)
    P = np.stack([rng.uniform(-1.5, 2.5, n), rng.uniform(-1.5, 2.5, n), rng.uniform(-1.5, L + 1.5, n)], 1).astype(F32)
    for a, N in ((0, TW), (1, TH), (2, L)):
        sel = rng.random(n) < 0.3
        P[sel, a] = (rng.integers(-4, 2 * N + 4, sel.sum()) / (2.0 * (N if a < 2 else 1))).astype(F32)
        sel = rng.random(n) < 0.1
        P[sel, a] = np.nextafter(P[sel, a], rng.choice([-1, 1], sel.sum()).astype(F32) * np.inf)
        sel = rng.random(n) < 0.05
        P[sel, a] = rng.choice(sp, sel.sum())
    return P


def suite_layered(rng, rows, quick, target):
    import moderngl
    stype = {"2darray": "sampler2DArray", "3d": "sampler3D"}[target]
    if target == "2darray":
        sizes = [(8, 8, 3), (5, 3, 4), (16, 4, 1), (1, 1, 2)] if not quick else [(5, 3, 4)]
        group = "sampler2DArray (texture_array)"
    else:
        sizes = [(8, 8, 8), (5, 3, 4), (4, 16, 2), (1, 1, 1), (2, 4, 16)] if not quick else [(5, 3, 4)]
        group = "sampler3D (texture3d)"
    for size in sizes:
        TW, TH, L = size
        for dt in ("f1", "f4"):
            for (mn, mg, mip) in (FILTERS[:10] if not quick else FILTERS[:6]):
                mipm = mip != "none"
                if mipm and max(TW, TH) == 1 and target == "2darray":
                    continue
                tex, mt = make_layered(rng, target, size, dt, mipm)
                tex.filter = (GLF[(mn, mip)], GLF[(mg, "none")])
                for wrapmode in (("repeat", "clamp_edge", "clamp_border") if not mipm else ("repeat", "clamp_edge")):
                    sampler = None
                    if wrapmode == "clamp_border":
                        border = tuple(rng.uniform(-2, 2, 4).astype(F32).tolist())
                        sampler = context().sampler(border_color=border, filter=(GLF[(mn, mip)], GLF[(mg, "none")]))
                        bv = np.array(border, F32) if dt == "f4" else minps(maxps(np.array(border, F32), F32(0)), F32(1))
                    else:
                        tex.repeat_x = tex.repeat_y = (wrapmode == "repeat")
                        if target == "3d":
                            tex.repeat_z = (wrapmode == "repeat")
                        bv = np.zeros(4, F32)
                    for op in ("tex", "txl", "txb", "txd"):
                        P = layered_coords(rng, TW, TH, L, rng.random() < 0.6)
                        extra = rng.uniform(-1.5, 4, NPIX).astype(F32)
                        gx = (rng.normal(0, 1, (NPIX, 3)) * 2.0 ** rng.uniform(-4, 3, (NPIX, 1)) / max(TW, TH)).astype(F32)
                        gy = (rng.normal(0, 1, (NPIX, 3)) * 2.0 ** rng.uniform(-4, 3, (NPIX, 1)) / max(TW, TH)).astype(F32)
                        if target == "2darray":
                            gx[:, 2] = gy[:, 2] = 0
                        smp = dict(min=mn, mag=mg, mip=mip, wrap=(wrapmode,) * 3, border_v=bv)
                        kw = dict(op=op, lod=extra, bias=extra, dPdx=gx, dPdy=gy)
                        c0 = np.zeros((NPIX, 4), F32)
                        c0[:, :3], c0[:, 3] = P, extra
                        if op == "txd":
                            c1 = np.zeros((NPIX, 4), F32)
                            c2 = np.zeros((NPIX, 4), F32)
                            c1[:, :3], c2[:, :3] = gx, gy
                            body = ("color = textureGrad(tex, c0.xyz, c1.xy, c2.xy);" if target == "2darray"
                                    else "color = textureGrad(tex, c0.xyz, c1.xyz, c2.xyz);")
                            got = render(stype, body, [c0, c1, c2], tex, sampler=sampler)
                        else:
                            got = render(stype, BODY[op], [c0], tex, sampler=sampler)
                        tags = {target, "f1" if dt == "f1" else "f4", "lod" if (mip != "none" or mn != mg) else "nolod"}
                        record(rows, group, tags,
                               lambda mt=mt, smp=smp, P=P, kw=kw: sample(mt, smp, P, W=RW, H=RH, **kw), got)


def get_image(tex, gt, tgt, level, shape, dt, comps):
    lib = gl()
    lib.glActiveTexture(0x84C0 + 31)
    lib.glBindTexture(gt, tex.glo)
    lib.glPixelStorei(0x0D05, 1)
    buf = np.zeros(shape, np.uint8 if dt == "f1" else F32)
    lib.glGetTexImage(tgt, level, {1: 0x1903, 3: 0x1907, 4: 0x1908}[comps], 0x1401 if dt == "f1" else 0x1406,
                      buf.ctypes.data)
    return buf


def suite_mipmaps(rng, rows, quick):
    c = context()
    for dt in ("f1", "f4"):
        gen = (lambda shape: rng.integers(0, 256, shape).astype(np.uint8)) if dt == "f1" else \
              (lambda shape: rng.uniform(-2, 2, shape).astype(F32))
        same = lambda a, b: (a.view(np.uint32 if dt == "f4" else np.uint8) == b.view(np.uint32 if dt == "f4" else np.uint8)).all(-1)
        for comps in ((4, 3) if dt == "f1" else (4,)):
            for (W, H, L) in ((8, 8, 3), (5, 3, 2), (17, 9, 2), (1, 6, 3)):
                base = gen((L, H, W, comps))
                tex = c.texture_array((W, H, L), comps, base.tobytes(), dtype=dt)
                tex.build_mipmaps()
                prev = base
                for k in range(1, int(np.floor(np.log2(max(W, H)))) + 1):
                    w, h = max(1, W >> k), max(1, H >> k)
                    got = get_image(tex, 0x8C1A, 0x8C1A, k, (L, h, w, comps), dt, comps)
                    ok = same(got, np.stack([gen_level(prev[l], w, h, dt) for l in range(L)]))
                    r = rows.setdefault("build_mipmaps: texture_array (per layer = 2D blit chain)", [0, 0, 0])
                    r[0] += 1; r[1] += ok.size; r[2] += int((~ok).sum())
                    prev = got
            for N in (8, 5, 16, 1):
                base = gen((6, N, N, comps))
                tex = c.texture_cube((N, N), comps, base.tobytes(), dtype=dt)
                tex.build_mipmaps()
                prev = base
                for k in range(1, int(np.floor(np.log2(N))) + 1):
                    w = max(1, N >> k)
                    got = np.stack([get_image(tex, 0x8513, 0x8515 + f, k, (w, w, comps), dt, comps) for f in range(6)])
                    ok = same(got, np.stack([gen_level(prev[f], w, w, dt) for f in range(6)]))
                    r = rows.setdefault("build_mipmaps: texture_cube (per face = 2D blit chain)", [0, 0, 0])
                    r[0] += 1; r[1] += ok.size; r[2] += int((~ok).sum())
                    prev = got
            for (W, H, D) in ((8, 8, 8), (5, 3, 4), (4, 4, 16), (7, 2, 3), (2, 2, 5), (3, 3, 3)):
                base = gen((D, H, W, comps))
                tex = c.texture3d((W, H, D), comps, base.tobytes(), dtype=dt)
                tex.build_mipmaps()
                prev = base
                for k in range(1, int(np.floor(np.log2(max(W, H, D)))) + 1):
                    w, h, d = max(1, W >> k), max(1, H >> k), max(1, D >> k)
                    got = get_image(tex, 0x806F, 0x806F, k, (d, h, w, comps), dt, comps)
                    ok = same(got, gen_level3d(prev, w, h, d, dt))
                    r = rows.setdefault("build_mipmaps: texture3d (trilinear blit, r = slice centre)", [0, 0, 0])
                    r[0] += 1; r[1] += ok.size; r[2] += int((~ok).sum())
                    prev = got


def suite_size_fetch(rng, rows, quick):
    c = context()
    vid = vector_ids(RW, RH)
    yy, xx = np.mgrid[0:RH, 0:RW]
    e0 = ((yy % 2 == 0) & (xx % 4 == 0)).ravel()
    for kind in ("cube", "array", "3d"):
        for mipm in (False, True):
            if kind == "cube":
                tex, sizes, st, nd = c.texture_cube((16, 16), 4, None, dtype="f4"), (16, 16, 1), "samplerCube", 2
            elif kind == "array":
                tex, sizes, st, nd = c.texture_array((12, 5, 7), 4, None, dtype="f4"), (12, 5, 7), "sampler2DArray", 3
            else:
                tex, sizes, st, nd = c.texture3d((12, 5, 20), 4, None, dtype="f4"), (12, 5, 20), "sampler3D", 3
            if mipm:
                tex.build_mipmaps()
            nl = int(np.floor(np.log2(max(sizes[0], sizes[1], sizes[2] if kind == "3d" else 1)))) + 1 if mipm else 1
            lod = rng.integers(-2, nl + 2, NPIX).astype(np.int32)
            co = np.zeros((NPIX, 4), F32)
            co[:, 0] = lod.view(F32)
            out = f"ivec4(textureSize(tex, floatBitsToInt(c0.x)), {'0, 0' if nd == 2 else '0'})"
            got = render(st, f"color = {out};", [co], tex, out_dtype="i4")
            first = np.zeros(vid.max() + 1, np.int64)
            first[vid[e0]] = lod[e0]
            l0 = first[vid]                      # the lod of element 0 of the 8-pixel vector
            ok = (l0 >= 0) & (l0 <= nl - 1)
            ex = np.zeros((NPIX, 4), np.int64)
            ex[:, 0] = np.maximum(1, sizes[0] >> np.clip(l0, 0, 31))
            ex[:, 1] = np.maximum(1, sizes[1] >> np.clip(l0, 0, 31))
            if kind == "array":
                ex[:, 2] = sizes[2]
            if kind == "3d":
                ex[:, 2] = np.maximum(1, sizes[2] >> np.clip(l0, 0, 31))
            ex[~ok, :3] = 0
            r = rows.setdefault("textureSize: cube (ivec2), array (ivec3, layers), 3D (ivec3)", [0, 0, 0])
            r[0] += 1; r[1] += NPIX; r[2] += int((got != ex).any(1).sum())
    for kind in ("array", "3d"):
        for dt, comps in (("f4", 4), ("f1", 4), ("f1", 3), ("f4", 1)):
            for mipm in (False, True):
                sz = (6, 5, 4) if kind == "array" else (6, 5, 9)
                nl = int(np.floor(np.log2(max(sz[0], sz[1], sz[2] if kind == "3d" else 1)))) + 1 if mipm else 1
                base = rng.integers(0, 256, sz[::-1] + (comps,)).astype(np.uint8) if dt == "f1" else \
                    rng.uniform(-3, 3, sz[::-1] + (comps,)).astype(F32)
                tex = (c.texture_array if kind == "array" else c.texture3d)(sz, comps, base.tobytes(), dtype=dt)
                if mipm:
                    tex.build_mipmaps()
                gt = 0x8C1A if kind == "array" else 0x806F
                levels = []
                for k in range(nl):
                    w, h = max(1, sz[0] >> k), max(1, sz[1] >> k)
                    z = sz[2] if kind == "array" else max(1, sz[2] >> k)
                    buf = get_image(tex, gt, gt, k, (z, h, w, 4), dt, 4)
                    img = (mul(buf.astype(F32), RCP255) if dt == "f1" else buf).copy()
                    img[..., comps:3] = 0
                    if comps < 4:
                        img[..., 3] = 1
                    levels.append(img)
                P = np.stack([rng.integers(-2, sz[0] + 2, NPIX), rng.integers(-2, sz[1] + 2, NPIX),
                              rng.integers(-2, sz[2] + 2, NPIX), rng.integers(-1, nl + 1, NPIX)], 1).astype(np.int32)
                P[:2, 0] = [2 ** 31 - 1, -2 ** 31]
                got = render({"array": "sampler2DArray", "3d": "sampler3D"}[kind],
                             "color = texelFetch(tex, ivec3(floatBitsToInt(c0.x), floatBitsToInt(c0.y), "
                             "floatBitsToInt(c0.z)), floatBitsToInt(c0.w));", [P.view(F32)], tex)
                ex = np.zeros((NPIX, 4), F32)
                if comps < 4:
                    ex[:, 3] = 1
                for k in range(nl):
                    Lv = levels[k]
                    x, y, z, l = P[:, 0], P[:, 1], P[:, 2], P[:, 3]
                    inb = (l == k) & (z >= 0) & (z < Lv.shape[0]) & (y >= 0) & (y < Lv.shape[1]) & (x >= 0) & (x < Lv.shape[2])
                    ex[inb] = Lv[z[inb], y[inb], x[inb]]
                r = rows.setdefault("texelFetch: array / 3D (out of range level, x, y, layer/z -> 0)", [0, 0, 0])
                r[0] += 1; r[1] += NPIX; r[2] += nbad(got, ex)


ABLATIONS = [
    ("cube LINEAR filtered per face with CLAMP_TO_EDGE (no seamless)", dict(seamless_model=False), {"seam_lin"}),
    ("cube f1 LINEAR: 8-bit AoS filter, per face", dict(cube_aos_linear=True, seamless_model=False), {"seam_lin"}),
    ("seamless corner branch chosen per pixel, not per 8-pixel vector", dict(corner_per_vector=False), {"seam_lin"}),
    ("cube face coords (sc/|ma|)*0.5 + 0.5", dict(cube_coord="div_then_half"), {"cube"}),
    ("cube LOD from quad differences of projected face coords", dict(cube_lod="quad_face_coords"), {"cube_lod"}),
    ("shadow LINEAR as fma lerps of 0.0/1.0 (not masked weights)", dict(shadow_lerp="fma01"), {"shadow_lin"}),
    ("shadow reference not clamped to [0, 1]", dict(ref_clamp=False), {"shadow"}),
    ("textureProj divides by q (not * (1/q))", dict(proj="div"), {"proj"}),
    ("array layer = floor(r + 0.5) (not round-half-even)", dict(layer_round="floor_half"), {"2darray"}),
    ("3D rho without the r (depth) term", dict(rho3d_r=False), {"3d"}),
    ("Z24 upload rounds to nearest (not truncation)", dict(z24_upload="rint"), {"z24"}),
    ("Z24 to float as z / 16777215 exactly (not z * f32(1/16777215))", dict(z24_decode="div"), {"z24"}),
]


def main():
    quick = "--quick" in sys.argv
    rng = np.random.default_rng(20261216)
    c = context()
    print(f"renderer: {c.info['GL_RENDERER']}, GL {c.version_code}; GL_TEXTURE_CUBE_MAP_SEAMLESS enabled by "
          f"moderngl: {bool(gl().glIsEnabled(0x884F))}")
    rows = {}
    suite_cube_faces(rng, rows, quick)
    suite_cube(rng, rows, quick, seamless=True)
    suite_shadow_cube(rng, rows, quick)
    suite_depth_values(rng, rows, quick)
    suite_shadow2d(rng, rows, quick)
    suite_layered(rng, rows, quick, "2darray")
    suite_layered(rng, rows, quick, "3d")
    suite_cube(rng, rows, quick, seamless=False)
    suite_mipmaps(rng, rows, quick)
    suite_size_fetch(rng, rows, quick)
    print()
    print(f"| {'check (build_mipmaps rows count texels)':<92} | configs | lookups | mismatches |")
    print(f"|{'-' * 94}|--------:|--------:|-----------:|")
    tl = tb = 0
    for g, (nc, nl, nb) in rows.items():
        if g.startswith("  ("):
            print(f"| {g:<92} |         | {nl:>7} |            |")
            continue
        print(f"| {g:<92} | {nc:>7} | {nl:>7} | {nb:>10} |")
        tl += nl
        tb += nb
    print(f"| {'total':<92} |         | {tl:>7} | {tb:>10} |")
    print()
    print(f"| {'ablation (same measured lookups, one rule changed)':<70} | lookups | mismatches |")
    print(f"|{'-' * 72}|--------:|-----------:|")
    for name, change, tags in ABLATIONS:
        OPT.clear()
        OPT.update(DEFAULT_OPT)
        OPT.update(change)
        nl = nb = 0
        for etags, pred, got, chans in ENTRIES:
            if etags & tags:
                if "cube_aos_linear" in change and "f1" not in etags:
                    continue
                nl += got.shape[0]
                nb += nbad(got, pred(), chans)
        print(f"| {name:<70} | {nl:>7} | {nb:>10} |")
    OPT.clear()
    OPT.update(DEFAULT_OPT)
    return 0 if tb == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
