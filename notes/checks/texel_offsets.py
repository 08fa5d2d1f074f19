#!/usr/bin/env python3
"""Texel offsets (textureOffset, texelFetchOffset, textureProjOffset, textureLodOffset, textureGradOffset,
textureProjLodOffset, textureProjGradOffset) on Mesa 22.3.6 llvmpipe: a NumPy model (float32, op by op,
DAZ/FTZ) measured bit-exactly against the real driver through moderngl (headless EGL). Companion of
notes/llvmpipe-texel-offsets.md.

Standalone: numpy + moderngl only. Run with any such Python, e.g.
    /work/main/.venv/bin/python notes/checks/texel_offsets.py            # full (~100 s)
    /work/main/.venv/bin/python notes/checks/texel_offsets.py --quick    # ~15 s
It prints the GL limits, the agreement table (model vs llvmpipe) and an ablation table (the same lookups
re-predicted with one rule changed).

Each draw is 64x64 pixels with 4 colour attachments (RGBA32F, or RGBA32I for integer samplers): attachment k
holds the lookup with the k-th (compile-time constant) offset, so one draw measures 4 offsets x 4096 lookups.
Inputs come per pixel from texelFetch of RGBA32F textures.

Source: Debian tag mesa-22.3.6-1+deb12u1, src/gallium/auxiliary/gallivm/lp_bld_sample_soa.c
(lp_build_sample_wrap_nearest, lp_build_sample_wrap_linear, lp_build_fetch_texel), lp_bld_sample_aos.c
(lp_build_sample_wrap_nearest_int, lp_build_sample_wrap_linear_int, lp_build_sample_image_nearest/linear),
lp_bld_nir.c (nir_tex_src_offset), drivers/llvmpipe/lp_screen.c (PIPE_CAP_MIN/MAX_TEXEL_OFFSET).
The non-offset rules (wraps, lod, filters, AoS/SoA choice) are those of sampling_aos.py, sampling_soa.py,
derivatives_lod.py and sampling_cube_array_3d_shadow.py, whose model this script re-uses.
"""
import ctypes
import os
import sys
import time

os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
if os.path.exists("/usr/share/glvnd/egl_vendor.d/50_mesa.json"):
    os.environ.setdefault("__EGL_VENDOR_LIBRARY_FILENAMES", "/usr/share/glvnd/egl_vendor.d/50_mesa.json")

import numpy as np

# Switches used only by the ablation table; the model proper has them all at their defaults.
DEFAULT_OPT = dict(rule="source", aos="source", level="own", fetch="zero", edge="add_before_clamp",
                   proj="rcp_mul")
OPT = dict(DEFAULT_OPT)

# ====================================================================================================
# float32 / x86 primitives (as in sampling_soa.py): DAZ|FTZ on every op, minps/maxps, cvttps2dq, cvtps2dq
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
def bits(a): return np.asarray(a, F32).view(np.uint32)
def fromb(u): return np.asarray(u, np.uint32).view(F32)
def ifloor_fract(c):
    fl = floor(c); return fptosi(fl), sub(c, fl)

HALF = F32(0.5); ONE = F32(1.0); ZERO = F32(0.0)
MAX_FRACT = F32(1.0 - 2.0 ** -24)          # lp_build_fract_safe's clamp, 0x3F7FFFFF
RCP255 = F32(1.0 / 255.0)                  # 0x3B808081

def is_pot(n): return n > 0 and (n & (n - 1)) == 0

# ====================================================================================================
# The offset rules (the subject of this script)
# ====================================================================================================
def off_norm(u, off, nf):
    """u + float(off)/n: lp_build_int_to_float, lp_build_div (a true fdiv), lp_build_add."""
    return add(u, div(F32(off), nf))


def mirror(u):
    c = mul(u, HALF); fr = sub(c, np.rint(daz(c)).astype(F32)); c = np.abs(add(fr, fr)).astype(F32)
    return maxps(c, ZERO)


def wrap_nearest(u, n, pot, mode, off, n_off):
    """lp_build_sample_wrap_nearest (lp_bld_sample_soa.c:686) with the texel offset `off` (a Python int).
    n_off: the size the normalized offset is divided by (n; only the 'base level' ablation changes it)."""
    nf = F32(n)
    rule = OPT["rule"]
    if rule == "norm_all":                              # (ablation) u + off/n for every wrap
        u, off = off_norm(u, off, F32(n_off)), 0
    elif n_off != n:                                    # (ablation) offsets in base-level texels
        u, off = off_norm(u, off, F32(n_off)), 0
    if mode == "repeat":
        if pot:
            if rule == "float_all":                     # (ablation) floor(u*n + off)
                return fptosi(floor(add(mul(u, nf), F32(off)))) & I32(n - 1), None
            return iadd(fptosi(floor(mul(u, nf))), off) & I32(n - 1), None       # l.701-707
        if rule == "int_all":                           # (ablation) (trunc(fract(u)*n) + off) mod n
            f = minps(sub(u, floor(u)), MAX_FRACT)
            return (fptosi(mul(f, nf)).astype(np.int64) + off) % n, None
        u = off_norm(u, off, nf)                        # l.710-717
        f = minps(sub(u, floor(u)), MAX_FRACT)
        return fptosi(mul(f, nf)), None
    if mode == "clamp_edge":
        if rule == "int_all":                           # (ablation) trunc(u*n) + off
            i = iadd(fptosi(mul(u, nf)), off)
        else:
            i = fptosi(add(mul(u, nf), F32(off)))       # l.723-739: float add, then itrunc
        return np.clip(i, 0, n - 1).astype(I32), None
    if mode == "clamp_border":
        if rule == "float_all":
            i = fptosi(floor(add(mul(u, nf), F32(off))))
        else:
            i = iadd(fptosi(floor(mul(u, nf))), off)    # l.743-753: ifloor, then int add
        return i, (i < 0) | (i >= n)
    if mode == "mirror":
        u = off_norm(u, off, nf)                        # l.755-770
        i = fptosi(mul(mirror(u), nf))
        return np.minimum(i, I32(n - 1)).astype(I32), None
    raise ValueError(mode)


def wrap_linear(u, n, pot, mode, off, n_off):
    """lp_build_sample_wrap_linear (lp_bld_sample_soa.c:319) with the texel offset `off`."""
    nf = F32(n); nm1 = I32(n - 1); b0 = b1 = None
    rule = OPT["rule"]
    if rule == "norm_all" or n_off != n:
        u, off = off_norm(u, off, F32(n_off)), 0
    fo = F32(off)
    if mode == "repeat":
        if pot:                                         # l.339-352: (u*n - 0.5) + off
            if rule == "int_all":
                x0, w = ifloor_fract(sub(mul(u, nf), HALF)); x0 = iadd(x0, off)
            else:
                x0, w = ifloor_fract(add(sub(mul(u, nf), HALF), fo))
            x1 = iadd(x0, 1) & nm1; x0 = x0 & nm1
        else:                                           # l.355-370: u + off/n, then the npot wrap
            if rule == "int_all":
                f = sub(u, floor(u)); c = sub(mul(f, nf), HALF); neg = ~(daz(c) >= 0)
                x0, w = ifloor_fract(c); x0 = np.where(neg, nm1, x0).astype(np.int64)
                x0 = ((x0 + off) % n).astype(I32)
            else:
                u = off_norm(u, off, nf)
                f = sub(u, floor(u)); c = sub(mul(f, nf), HALF); neg = ~(daz(c) >= 0)
                x0, w = ifloor_fract(c); x0 = np.where(neg, nm1, x0).astype(I32)
            x1 = np.where(x0 != nm1, iadd(x0, 1), I32(0)).astype(I32)
    elif mode == "clamp_edge":                          # l.399-420: min(u*n + off, n) - 0.5, max 0
        if rule == "int_all":
            c = minps(mul(u, nf), nf); c = maxps(sub(c, HALF), ZERO)
            x0, w = ifloor_fract(c); x1 = np.clip(iadd(x0, 1 + off), 0, n - 1).astype(I32)
            x0 = np.clip(iadd(x0, off), 0, n - 1).astype(I32)
            return x0, x1, w, b0, b1
        if OPT["edge"] == "add_after_clamp":            # (ablation) min(u*n, n) + off
            c = add(minps(mul(u, nf), nf), fo)
        else:
            c = minps(add(mul(u, nf), fo), nf)
        c = maxps(sub(c, HALF), ZERO)
        x0, w = ifloor_fract(c); x1 = np.minimum(iadd(x0, 1), nm1).astype(I32)
    elif mode == "clamp_border":                        # l.444-462: (u*n + off) - 0.5
        if rule == "int_all":
            x0, w = ifloor_fract(sub(mul(u, nf), HALF)); x0 = iadd(x0, off)
        else:
            x0, w = ifloor_fract(sub(add(mul(u, nf), fo), HALF))
        x1 = iadd(x0, 1)
        b0 = (x0 < 0) | (x0 >= n); b1 = (x1 < 0) | (x1 >= n)
    elif mode == "mirror":                              # l.466-480: u + off/n, then mirror
        u = off_norm(u, off, nf)
        x0, w = ifloor_fract(sub(mul(mirror(u), nf), HALF))
        x1 = np.minimum(iadd(x0, 1), nm1).astype(I32)
        x0 = np.maximum(x0, I32(0)).astype(I32)
    else:
        raise ValueError(mode)
    return x0, x1, w, b0, b1


def aos_nearest_index(s, size, wrap, pot, off, n_off):
    """lp_bld_sample_aos.c lp_build_sample_image_nearest (l.438) + _wrap_nearest_int (l.78)."""
    rule = OPT["rule"]
    if rule == "norm_all" or n_off != size:
        s, off = off_norm(s, off, F32(n_off)), 0
    sc = mul(s, F32(size))
    if rule == "float_all":
        i = fptosi(floor(add(sc, F32(off))))
    else:
        i = iadd(fptosi(floor(sc)), off)                 # l.485-497: ifloor, then int add
    if wrap == "repeat":
        if pot: return (i & np.int32(size - 1)).astype(np.int64)
        if rule == "int_all":
            f = sub(s, floor(s)); f = np.where(np.isnan(f), MAX_FRACT, np.minimum(f, MAX_FRACT)).astype(F32)
            return (fptosi(mul(f, F32(size))).astype(np.int64) + off) % size
        s = off_norm(s, off, F32(size))                  # l.99-110: s + off/W, fract_safe, *W, trunc
        f = sub(s, floor(s)); f = np.where(np.isnan(f), MAX_FRACT, np.minimum(f, MAX_FRACT)).astype(F32)
        return fptosi(mul(f, F32(size))).astype(np.int64)
    return np.clip(i.astype(np.int64), 0, size - 1)


def aos_linear_index(s, size, wrap, pot, off, n_off):
    """lp_bld_sample_aos.c lp_build_sample_image_linear (l.739) + _wrap_linear_int (l.214)."""
    rule = OPT["rule"]
    if rule == "norm_all" or n_off != size:
        s, off = off_norm(s, off, F32(n_off)), 0
    if wrap == "repeat" and not pot:
        if rule != "int_all":
            s = off_norm(s, off, F32(size))              # l.305-313
        f = sub(s, floor(s)); f = mul(f, F32(size)); f = mul(f, F32(256))
        u = iadd(cvtps2dq(f), -128); w = (u & 255).astype(np.int64); i0 = (u >> 8).astype(np.int64)
        i0 = np.where(i0 < 0, size - 1, i0); i0 = np.minimum(i0, size - 1)
        if rule == "int_all":
            i0 = (i0 + off) % size
        return i0, np.where(i0 != size - 1, i0 + 1, 0), w
    if rule == "float_all":
        u = iadd(cvtps2dq(add(mul(s, F32(size * 256)), F32(off * 256))), -128)
        w = (u & 255).astype(np.int64); i0 = (u >> 8).astype(np.int64)
    else:
        u = iadd(cvtps2dq(mul(s, F32(size * 256))), -128)
        w = (u & 255).astype(np.int64)
        i0 = iadd(u >> 8, off).astype(np.int64)          # l.834-844: (u >> 8) + off; weight from u
    if wrap == "repeat":
        i0 = i0 & (size - 1); return i0, np.where(i0 != size - 1, i0 + 1, 0), w
    lm = i0 >= 0; um = i0 < size - 1
    c0 = np.where(lm, i0, 0); c0 = np.where(um, c0, size - 1)
    return c0, np.where(lm & um, c0 + 1, c0), w


# ====================================================================================================
# The rest of the sampler (from sampling_cube_array_3d_shadow.py, without cubes): lerps, shadow compare,
# vectors and quads, rho, lod, filters, the AoS/SoA choice
# ====================================================================================================
def lerp(w, v0, v1):
    return fma(w, sub(v1, v0), v0)

def masklerp(w, m0, m1):
    w2 = sub(F32(1), w)
    return add(np.where(m1, w, F32(0)), np.where(m0, w2, F32(0)))

def masklerp2d(w0, w1, m00, m01, m10, m11):
    return lerp(w1, masklerp(w0, m00, m01), masklerp(w0, m10, m11))

def lerp8(w, v0, v1):
    d = v1.astype(np.int64) - v0.astype(np.int64)
    t = (w * (d * 128) + 0x4000) >> 15
    return (v0.astype(np.int64) + (t & 0xFF)) & 0xFF

def vector_ids(W, H):
    yy, xx = np.mgrid[0:H, 0:W]
    return ((yy // 2) * (W // 4) + (xx // 4)).ravel()
def lanes(A):
    H, W = A.shape[:2]
    return A.reshape(H // 2, 2, W // 2, 2, *A.shape[2:]).swapaxes(1, 2).reshape(H // 2, W // 2, 4, *A.shape[2:])
def unlanes(Q):
    qh, qw = Q.shape[:2]
    return Q.reshape(qh, qw, 2, 2, *Q.shape[3:]).swapaxes(1, 2).reshape(qh * 2, qw * 2, *Q.shape[3:])
def any_vec(mask, vid):
    g = np.zeros(vid.max() + 1, bool); np.logical_or.at(g, vid, mask); return g[vid]
def quad_tl(v, W, H):
    q = lanes(np.asarray(v).reshape(H, W, *np.shape(v)[1:]))
    t = q[:, :, 0]
    return unlanes(np.stack([t] * 4, 2)).reshape(np.shape(v))

def fast_log2(x):
    b = bits(x)
    e = ((b >> 23) & 255).astype(np.int64) - 128
    mnt = fromb((b & 0x7FFFFF) | 0x3F800000)
    return add(e.astype(F32), mnt)
def ilog2_sqrt(x):
    return ((((bits(x) >> 23) & 255).astype(np.int64) - 126) >> 1)

def rho_implicit(tex, s, t, r, W, H, Wb, Hb, Db):
    def pk(v):
        q = lanes(np.asarray(v, F32).reshape(H, W))
        return sub(q[..., 1], q[..., 0]), sub(q[..., 2], q[..., 0])
    dsdx, dsdy = pk(s); dtdx, dtdy = pk(t)
    sq = lambda a, n: (lambda b: mul(b, b))(mul(a, F32(n)))
    rx = add(sq(dsdx, Wb), sq(dtdx, Hb)); ry = add(sq(dsdy, Wb), sq(dtdy, Hb))
    if tex.target == "3d":
        q = lanes(np.asarray(r, F32).reshape(H, W))
        drdx = sub(q[..., 1], q[..., 0]); drdy_neg = sub(q[..., 0], q[..., 2])
        rx = add(rx, sq(drdx, Db)); ry = add(ry, sq(drdy_neg, Db))
    rho = maxps(rx, ry)
    return unlanes(np.stack([rho] * 4, 2)).ravel()

def rho_from_derivs(tex, dsdx, dtdx, drdx, dsdy, dtdy, drdy, Wb, Hb, Db):
    sq = lambda a, n: (lambda b: mul(b, b))(mul(F32(n), a))
    rx = add(sq(dsdx, Wb), sq(dtdx, Hb)); ry = add(sq(dsdy, Wb), sq(dtdy, Hb))
    if tex.target == "3d":
        rx = add(rx, sq(drdx, Db)); ry = add(ry, sq(drdy, Db))
    rho = maxps(rx, ry)
    return np.where(np.isfinite(rho), rho, ZERO).astype(F32)

def _or(*ms):
    r = None
    for m in ms:
        if m is not None: r = m if r is None else (r | m)
    return r

class Tex:
    """levels[k]: (depth or layers, h, w, 4) decoded texels (float32; int64 for integer textures)."""
    def __init__(self, target, levels, dtype, bytes_levels=None, depth=False):
        self.target, self.levels, self.dtype = target, levels, dtype
        self.bytes_levels = bytes_levels
        self.depth = depth
        z, h, w = levels[0].shape[:3]
        self.w0, self.h0, self.z0 = w, h, z
    @property
    def nlev(self): return len(self.levels)

def img_nearest(tex, smp, k, co, aos=False):
    lv = tex.levels[k]; Z, h, w = lv.shape[:3]
    off = co["off"]
    tg = tex.target
    nb = lambda ax, n: n if OPT["level"] == "own" else (tex.w0, tex.h0, tex.z0)[ax]
    if aos and tex.bytes_levels is not None:
        bl = tex.bytes_levels[k]
        x = aos_nearest_index(co["s"], w, smp["wrap"][0], is_pot(tex.w0), off[0], nb(0, w))
        y = aos_nearest_index(co["t"], h, smp["wrap"][1], is_pot(tex.h0), off[1], nb(1, h))
        if tg == "3d": z = aos_nearest_index(co["r"], Z, smp["wrap"][2], is_pot(tex.z0), off[2], nb(2, Z))
        else: z = co["layer"]
        return ("bytes", bl[np.clip(z, 0, Z - 1), y, x])
    x, bx = wrap_nearest(co["s"], w, is_pot(tex.w0), smp["wrap"][0], off[0], nb(0, w))
    y, by = wrap_nearest(co["t"], h, is_pot(tex.h0), smp["wrap"][1], off[1], nb(1, h))
    bz = None
    if tg == "3d": z, bz = wrap_nearest(co["r"], Z, is_pot(tex.z0), smp["wrap"][2], off[2], nb(2, Z))
    else: z = co["layer"]
    bm = _or(bx, by, bz)
    t = lv[np.clip(z, 0, Z - 1), np.clip(y, 0, h - 1), np.clip(x, 0, w - 1)]
    if bm is not None:
        t = np.where(bm[:, None], smp["border_v"][None, :], t)
    if smp.get("compare") is not None:
        m = smp["compare"](co["ref"], t[:, 0])
        t = np.repeat(np.where(m, ONE, ZERO)[:, None], 4, 1).astype(F32)
    return ("float", t)

def img_linear(tex, smp, k, co, vid, linear_mask=None, aos=False):
    lv = tex.levels[k]; Z, h, w = lv.shape[:3]
    off = co["off"]
    tg = tex.target
    nb = lambda ax, n: n if OPT["level"] == "own" else (tex.w0, tex.h0, tex.z0)[ax]
    if aos and tex.bytes_levels is not None:
        bl = tex.bytes_levels[k]
        x0, x1, ws = aos_linear_index(co["s"], w, smp["wrap"][0], is_pot(tex.w0), off[0], nb(0, w))
        y0, y1, wt = aos_linear_index(co["t"], h, smp["wrap"][1], is_pot(tex.h0), off[1], nb(1, h))
        ws, wt = ws[:, None], wt[:, None]
        def sl(z):
            z = np.clip(z, 0, Z - 1)
            return lerp8(wt, lerp8(ws, bl[z, y0, x0], bl[z, y0, x1]), lerp8(ws, bl[z, y1, x0], bl[z, y1, x1]))
        if tg == "3d":
            z0, z1, wr = aos_linear_index(co["r"], Z, smp["wrap"][2], is_pot(tex.z0), off[2], nb(2, Z))
            return ("bytes", lerp8(wr[:, None], sl(z0), sl(z1)))
        return ("bytes", sl(co["layer"]))
    x0, x1, fs, bx0, bx1 = wrap_linear(co["s"], w, is_pot(tex.w0), smp["wrap"][0], off[0], nb(0, w))
    y0, y1, ft, by0, by1 = wrap_linear(co["t"], h, is_pot(tex.h0), smp["wrap"][1], off[1], nb(1, h))
    if tg == "3d":
        z0, z1, fr, bz0, bz1 = wrap_linear(co["r"], Z, is_pot(tex.z0), smp["wrap"][2], off[2], nb(2, Z))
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
    return ("float", c0)

def sample(tex, smp, P, off, op="tex", W=64, H=64, lod=None, bias=None, dPdx=None, dPdy=None, ref=None):
    """P: (n, 3) coords (s, t, r or layer) as the sampler gets them (after the projection); off: (ox, oy, oz).
    Returns (n, 4): float32 as the shader sees it (int64 for integer textures)."""
    n = W * H
    vid = vector_ids(W, H)
    mn, mg, mip = smp["min"], smp["mag"], smp["mip"]
    tg = tex.target
    first, last = 0, tex.nlev - 1
    if tex.nlev == 1:
        mip = "none"
    wrap = list(smp["wrap"])
    smp = dict(smp, wrap=wrap)
    explicit = op == "txl"; has_bias = op == "txb"; has_derivs = op == "txd"
    if explicit or has_bias or has_derivs:
        per = "pixel" if (mip != "none" or mn != mg) else "one"
    else:
        per = "quad" if (mip != "none" or mn != mg) else "one"
    simple = lambda w: w in ("repeat", "clamp_edge")
    use_aos = (tex.dtype == "f1" and smp.get("compare") is None and simple(wrap[0]) and simple(wrap[1])
               and (tg != "3d" or simple(wrap[2])) and (per != "pixel" or mn == mg))
    if OPT["aos"] == "soa":                              # (ablation) an offset sends f1 to the float path
        use_aos = False
    s, t, r = (np.asarray(P[:, i], F32) for i in range(3))
    co = dict(s=s, t=t, r=r, off=(0, 0, 0) if OPT["rule"] == "ignore" else off)
    derivs = None
    if tg == "2darray":
        co["layer"] = np.clip(cvtps2dq(r), 0, tex.z0 - 1)
    else:
        co["layer"] = np.zeros(n, np.int64)
    if has_derivs:
        derivs = (np.asarray(dPdx[:, 0], F32), np.asarray(dPdx[:, 1], F32), np.asarray(dPdx[:, 2], F32),
                  np.asarray(dPdy[:, 0], F32), np.asarray(dPdy[:, 1], F32), np.asarray(dPdy[:, 2], F32))
    if smp.get("compare") is not None:
        co["ref"] = maxps(minps(np.asarray(ref, F32), ONE), ZERO)
    # ---- LOD (derivatives_lod.py); the offset plays no part in it
    Wb, Hb, Db = tex.w0, tex.h0, tex.z0
    zi = np.zeros(n, np.int64)
    fp = np.zeros(n, F32); pos = np.zeros(n, bool); ipart = zi.copy(); done = False
    if mn != mg or mip != "none":
        if explicit:
            lod = np.asarray(lod, F32)
            if per == "quad": lod = quad_tl(lod, W, H)
        else:
            if derivs is not None:
                rho = rho_from_derivs(tex, *derivs, Wb, Hb, Db)
                if per == "quad": rho = quad_tl(rho, W, H)
            else:
                rho = rho_implicit(tex, s, t, r, W, H, Wb, Hb, Db)
            if not has_bias and mip in ("none", "nearest"):
                ipart = ilog2_sqrt(rho); pos = ugt(rho, ONE); done = True
            else:
                lod = mul(fast_log2(rho), HALF)
                if has_bias:
                    b = np.asarray(bias, F32)
                    if per == "quad": b = quad_tl(b, W, H)
                    lod = add(lod, b)
        if not done:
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
        out = None
        for k in np.unique(lv):
            sel = lv == k
            if filt == "nearest":
                _, val = img_nearest(tex, smp, int(k), co, aos=aos)
            else:
                _, val = img_linear(tex, smp, int(k), co, vid, linear_mask=lmask, aos=aos)
            if out is None: out = np.zeros_like(val)
            out[sel] = val[sel]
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
            qpos = quad_tl(pos, W, H)        # the 4-wide split: per quad, lod_positive of element 0
            c = np.where(qpos[:, None], aos_mip(mn, True), img(mg, l0, aos=True))
        return mul(c.astype(F32), RCP255)
    def mip_lerp(c0, lv1, filt, lmask, need):
        if mip != "linear":
            return c0
        c1 = img(filt, lv1, lmask)
        w = maxps(fp, ZERO)[:, None]
        return np.where(need[:, None], lerp(w, c0, c1), c0).astype(F32)
    if tex.dtype in INT_DT:                  # integer textures: NEAREST only, no conversion
        return img("nearest", l0)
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
    return c


def fetch_model(tex, xyz, lod, off):
    """lp_build_fetch_texel (lp_bld_sample_soa.c:3127): level = lod (checked against the levels), the
    offset added to the integer coordinates (l.3196-3222, int32 wrap-around), then the bounds test; out of
    bounds gives 0 (all four channels here: RGBA textures)."""
    x, y, z = (np.asarray(xyz[:, i]).astype(np.int64) for i in range(3))
    ex = np.zeros((len(x), 4), np.int64 if tex.dtype in INT_DT else F32)
    lod = np.asarray(lod).astype(np.int64)
    X = iadd(x, off[0]).astype(np.int64)
    Y = iadd(y, off[1]).astype(np.int64)
    Zc = iadd(z, off[2]).astype(np.int64) if tex.target == "3d" else z      # arrays: no offset on the layer
    if tex.target == "2d":
        Zc = np.zeros_like(z)
    for k in range(tex.nlev):
        Lv = tex.levels[k]
        D, h, w = Lv.shape[:3]
        if OPT["fetch"] == "clamp":                     # (ablation) the offset coordinate clamped to the edge
            inb = (lod == k) & (Zc >= 0) & (Zc < D)
            xx, yy = np.clip(X, 0, w - 1), np.clip(Y, 0, h - 1)
            ex[inb] = Lv[Zc[inb], yy[inb], xx[inb]]
            continue
        if OPT["fetch"] == "before":                    # (ablation) bounds tested before the offset is added
            inb = (lod == k) & (x >= 0) & (x < w) & (y >= 0) & (y < h) & (Zc >= 0) & (Zc < D)
            ex[inb] = Lv[Zc[inb], np.clip(Y, 0, h - 1)[inb], np.clip(X, 0, w - 1)[inb]]
            continue
        inb = (lod == k) & (X >= 0) & (X < w) & (Y >= 0) & (Y < h) & (Zc >= 0) & (Zc < D)
        ex[inb] = Lv[Zc[inb], Y[inb], X[inb]]
    return ex


# ====================================================================================================
# llvmpipe side (moderngl, headless EGL)
# ====================================================================================================
_ctx = None
_progs = {}
_gl = None
VS = "#version 330\nin vec2 pos;\nvoid main() { gl_Position = vec4(pos, 0.0, 1.0); }\n"
RW, RH = 64, 64          # render size: 4096 lookups per attachment
NPIX = RW * RH
NOUT = 4                 # colour attachments per draw, one offset each
INT_DT = ("i4", "u4", "i1", "u1", "i2", "u2")
GL_TEXTURE_WRAP = (0x2802, 0x2803, 0x8072)
GL_WRAP = {"repeat": 0x2901, "clamp_edge": 0x812F, "clamp_border": 0x812D, "mirror": 0x8370}
GLF = {("nearest", "none"): 0x2600, ("linear", "none"): 0x2601, ("nearest", "nearest"): 0x2700,
       ("linear", "nearest"): 0x2701, ("nearest", "linear"): 0x2702, ("linear", "linear"): 0x2703}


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
        _gl.glSamplerParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
        _gl.glSamplerParameterfv.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_float)]
        _gl.glGetIntegerv.argtypes = [ctypes.c_uint, ctypes.POINTER(ctypes.c_int)]
    return _gl


def render(samp_decl, lookups, coords_list, tex, sampler, int_out=False):
    """One full-screen draw of RW x RH pixels with NOUT colour attachments; output k = lookups[k] (a GLSL
    expression of vec4/ivec4 type). Pixel i reads c0, c1, ... from RGBA32F textures with texelFetch.
    Returns a list of (NPIX, 4) uint32 bit arrays."""
    import moderngl
    c = context()
    decl = "".join(f"uniform sampler2D coords{i};\n" for i in range(len(coords_list)))
    fet = "".join(f"    vec4 c{i} = texelFetch(coords{i}, ivec2(gl_FragCoord.xy), 0);\n"
                  for i in range(len(coords_list)))
    ov = "ivec4" if int_out else "vec4"
    outs = "".join(f"layout(location = {k}) out {ov} o{k};\n" for k in range(len(lookups)))
    body = "".join(f"    o{k} = {e};\n" for k, e in enumerate(lookups))
    fs = (f"#version 330\n{decl}uniform {samp_decl} tex;\n"
          f"{outs}void main() {{\n{fet}{body}}}\n")
    if fs not in _progs:
        prog = c.program(vertex_shader=VS, fragment_shader=fs)
        vbo = c.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], F32).tobytes())
        _progs[fs] = (prog, vbo, c.vertex_array(prog, [(vbo, "2f", "pos")]))
    prog, _, vao = _progs[fs]
    ctexs = []
    for i, co in enumerate(coords_list):
        if prog.get(f"coords{i}", None) is None:       # an input the shader does not use
            continue
        t = c.texture((RW, RH), 4, np.ascontiguousarray(co, F32).tobytes(), dtype="f4")
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        t.use(i + 1)
        prog[f"coords{i}"] = i + 1
        ctexs.append(t)
    od = "i4" if int_out else "f4"
    outs_t = [c.texture((RW, RH), 4, dtype=od) for _ in lookups]
    fbo = c.framebuffer(outs_t)
    fbo.use()
    tex.use(0)
    sampler.use(0)
    if prog.get("tex", None) is not None:
        prog["tex"] = 0
    vao.render(moderngl.TRIANGLE_STRIP)
    res = [np.frombuffer(fbo.read(components=4, dtype=od, attachment=k), np.uint32).reshape(-1, 4).copy()
           for k in range(len(lookups))]
    c.clear_samplers(0, 1)
    fbo.release()
    for t in outs_t + ctexs:
        t.release()
    return res


def to_bits(a):
    a = np.asarray(a)
    if a.dtype == F32:
        return a.view(np.uint32)
    return (a.astype(np.int64) & 0xFFFFFFFF).astype(np.uint32)


def nbad(got, exp, chans=4):
    return int((got[:, :chans] != to_bits(exp)[:, :chans]).any(1).sum())


ENTRIES = []             # (tags, predict(), measured, chans) for the ablation table


def record(rows, group, tags, predict, got, chans=4):
    b = nbad(got, predict(), chans)
    r = rows.setdefault(group, [0, 0, 0])
    r[0] += 1
    r[1] += got.shape[0]
    r[2] += b
    ENTRIES.append((tags, predict, got, chans))
    return b


def make_sampler(mn, mg, mip, wraps, border=None, compare=None):
    c = context()
    smp = c.sampler(filter=(GLF[(mn, mip)], GLF[(mg, "none")]))
    lib = gl()
    for pname, w in zip(GL_TEXTURE_WRAP, wraps):
        lib.glSamplerParameteri(smp._glo, pname, GL_WRAP[w])
    if border is not None:
        arr = (ctypes.c_float * 4)(*border)
        lib.glSamplerParameterfv(smp._glo, 0x1004, arr)
    if compare is not None:
        smp.compare_func = compare
    return smp


def random_levels(rng, shapes, dt):
    raw, lv, bl = [], [], []
    for (z, h, w) in shapes:
        b = None
        if dt == "f4":
            d = rng.uniform(-4, 4, (z, h, w, 4)).astype(F32)
            img = d
        elif dt == "f2":
            d = rng.uniform(-4, 4, (z, h, w, 4)).astype(np.float16)
            sel = rng.random(d.shape) < 0.05
            d[sel] = rng.integers(0, 0x7C00, sel.sum()).astype(np.uint16).view(np.float16)   # all finite halves
            img = d.astype(F32)
        elif dt == "f1":
            d = rng.integers(0, 256, (z, h, w, 4)).astype(np.uint8)
            b = d.astype(np.int64)
            img = mul(b.astype(F32), RCP255)
        else:                                   # 32-bit integers
            d = rng.integers(-2**31, 2**31, (z, h, w, 4)).astype(np.int64)
            if dt == "u4":
                d = d & 0xFFFFFFFF
            d = d.astype(np.int32 if dt == "i4" else np.uint32)
            img = d.astype(np.int64)
        raw.append(d), lv.append(img), bl.append(b)
    return raw, lv, bl


def make_texture(rng, target, size, dt, mipmapped):
    """size (w, h) for 2D, (w, h, layers|depth) otherwise. Every level gets random texels, written with
    glTexSubImage2D/3D."""
    c = context()
    TW, TH = size[:2]
    L = size[2] if len(size) > 2 else 1
    if target == "2d":
        tex, gt = c.texture((TW, TH), 4, None, dtype=dt), 0x0DE1
        nl = int(np.floor(np.log2(max(TW, TH)))) + 1 if mipmapped else 1
        shapes = [(1, max(1, TH >> k), max(1, TW >> k)) for k in range(nl)]
    elif target == "2darray":
        tex, gt = c.texture_array(size, 4, None, dtype=dt), 0x8C1A
        nl = int(np.floor(np.log2(max(TW, TH)))) + 1 if mipmapped else 1
        shapes = [(L, max(1, TH >> k), max(1, TW >> k)) for k in range(nl)]
    else:
        tex, gt = c.texture3d(size, 4, None, dtype=dt), 0x806F
        nl = int(np.floor(np.log2(max(TW, TH, L)))) + 1 if mipmapped else 1
        shapes = [(max(1, L >> k), max(1, TH >> k), max(1, TW >> k)) for k in range(nl)]
    if mipmapped:
        tex.build_mipmaps()
    raw, lv, bl = random_levels(rng, shapes, dt)
    lib = gl()
    lib.glActiveTexture(0x84C0 + 31)
    lib.glBindTexture(gt, tex.glo)
    lib.glPixelStorei(0x0CF5, 1)
    fmt = 0x8D99 if dt in INT_DT else 0x1908                       # GL_RGBA_INTEGER / GL_RGBA
    typ = {"f4": 0x1406, "f2": 0x140B, "f1": 0x1401, "i4": 0x1404, "u4": 0x1405}[dt]
    for k, d in enumerate(raw):
        z, h, w = d.shape[:3]
        if target == "2d":
            lib.glTexSubImage2D(gt, k, 0, 0, w, h, fmt, typ, np.ascontiguousarray(d[0]).tobytes())
        else:
            lib.glTexSubImage3D(gt, k, 0, 0, 0, w, h, z, fmt, typ, np.ascontiguousarray(d).tobytes())
    lib.glBindTexture(gt, 0)
    return tex, Tex(target, lv, dt, bytes_levels=bl if dt == "f1" else None)


# ---------------------------------------------------------------------------------------------------
# inputs
# ---------------------------------------------------------------------------------------------------
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-40, -1e-40, 1e30, -1e30,
                    3e9, -3e9, 2.0 ** 24, -2.0 ** 24, 1e-30, 0.49999997, 0.50000006, -1e-9], F32)


def coords(rng, dims, smooth, nlev):
    """(NPIX, 3) coordinates; the third is the layer for arrays. Near texel edges of a random level,
    negative, huge, special; or quad-smooth (for the implicit lod)."""
    n = NPIX
    if smooth:
        qh, qw = RH // 2, RW // 2
        base = rng.uniform(-1.5, 2.5, (qh, qw, 3))
        base[..., 2] = rng.uniform(-1, dims[2] + 1, (qh, qw))
        sc = (2.0 ** rng.uniform(-4, np.log2(max(dims)) + 2, (qh, qw, 1))) / np.array(dims, float)
        gx = rng.normal(0, 1, (qh, qw, 3)) * sc
        gy = rng.normal(0, 1, (qh, qw, 3)) * sc
        d = np.zeros((RH, RW, 3))
        for j in range(2):
            for i in range(2):
                d[j::2, i::2] = base + i * gx + j * gy
        return d.reshape(-1, 3).astype(F32)
    P = np.stack([rng.uniform(-2.5, 3.5, n), rng.uniform(-2.5, 3.5, n), rng.uniform(-1.5, dims[2] + 1.5, n)],
                 1).astype(F32)
    for a, N in ((0, dims[0]), (1, dims[1]), (2, dims[2])):
        lvl = rng.integers(0, nlev, n)
        Nk = np.maximum(1, N >> lvl)
        sel = rng.random(n) < 0.35                       # texel edges and centres k/(2n) of some level
        P[sel, a] = (rng.integers(-6 * Nk[sel] - 4, 8 * Nk[sel] + 4) / (2.0 * Nk[sel])).astype(F32)
        sel = rng.random(n) < 0.12                       # and their one-ulp neighbours
        P[sel, a] = np.nextafter(P[sel, a], rng.choice([-1, 1], sel.sum()).astype(F32) * np.inf)
        sel = rng.random(n) < 0.03                       # large magnitudes
        P[sel, a] = (rng.choice([-1, 1], sel.sum()) * 2.0 ** rng.uniform(-30, 40, sel.sum())).astype(F32)
        sel = rng.random(n) < 0.05
        P[sel, a] = rng.choice(SPECIAL, sel.sum())
    return P


def random_offsets(rng, dimo):
    """NOUT offsets, each component in [-32, 31] (the GL limits); extremes and small values favoured."""
    out = []
    for k in range(NOUT):
        o = []
        for _ in range(dimo):
            u = rng.random()
            o.append(int(rng.choice([-32, 31, 0])) if u < 0.2 else int(rng.integers(-3, 4)) if u < 0.6
                     else int(rng.integers(-32, 32)))
        out.append(tuple(o) + (0,) * (3 - dimo))
    return out


def glsl_ivec(o, dimo):
    return f"ivec{dimo}({', '.join(str(v) for v in o[:dimo])})" if dimo > 1 else str(o[0])


def project(P, q):
    """nir_lower_tex project_src (lower_txp = ~0, lp_bld_nir.c:2782): x * frcp(q), frcp a true 1/q."""
    if OPT["proj"] == "div":
        return div(P, q)
    return mul(P, div(F32(1), q))


# GLSL ops and how the sampler sees them. a = "c0.xy" style coordinate swizzle per target
def lookup_expr(op, target, dimo, O, shadow=False):
    oc = {"2d": "c0.xy", "2darray": "c0.xyz", "3d": "c0.xyz"}[target]
    if shadow:
        oc = "c0.xyz"
    pj = {"2d": "vec3(c0.xy, c1.w)", "3d": "vec4(c0.xyz, c1.w)"}.get(target)
    if shadow:
        pj = "vec4(c0.xyz, c1.w)"
    g = {"2d": "xy", "2darray": "xy", "3d": "xyz"}[target]
    e = {"off": f"textureOffset(tex, {oc}, {O})",
         "offb": f"textureOffset(tex, {oc}, {O}, c0.w)",
         "lod": f"textureLodOffset(tex, {oc}, c0.w, {O})",
         "grad": f"textureGradOffset(tex, {oc}, c1.{g}, c2.{g}, {O})",
         "proj": f"textureProjOffset(tex, {pj}, {O})",
         "projlod": f"textureProjLodOffset(tex, {pj}, c0.w, {O})",
         "projgrad": f"textureProjGradOffset(tex, {pj}, c1.{g}, c2.{g}, {O})"}[op]
    if shadow:
        return f"vec4({e}, 0.0, 0.0, 1.0)"
    return e


OPS = {"2d": ["off", "offb", "lod", "grad", "proj", "projlod", "projgrad"],
       "2darray": ["off", "offb", "lod", "grad"],
       "3d": ["off", "offb", "lod", "grad", "proj", "projlod", "projgrad"]}
SAMPLER_TYPE = {"2d": "sampler2D", "2darray": "sampler2DArray", "3d": "sampler3D"}
FILTERS = [("nearest", "nearest", "none"), ("linear", "linear", "none"), ("linear", "nearest", "none"),
           ("nearest", "linear", "none"), ("linear", "linear", "linear"), ("nearest", "nearest", "nearest"),
           ("nearest", "nearest", "linear"), ("linear", "linear", "nearest"), ("linear", "nearest", "linear"),
           ("nearest", "linear", "linear")]


def run_lookups(rng, rows, group, tags, target, tex, mt, smp_gl, smp, op, quick, shadow=None, int_out=False):
    """One draw: NOUT lookups of GLSL op `op`, each with its own constant offset."""
    dims = (mt.w0, mt.h0, mt.z0)
    dimo = 3 if target == "3d" else 2
    smooth = op in ("off", "offb", "proj") and rng.random() < 0.6
    P = coords(rng, dims, smooth, mt.nlev)
    c0 = np.zeros((NPIX, 4), F32); c1 = np.zeros((NPIX, 4), F32); c2 = np.zeros((NPIX, 4), F32)
    c0[:, :3] = P
    extra = rng.uniform(-1.5, mt.nlev + 1, NPIX).astype(F32)             # lod or bias
    extra[rng.random(NPIX) < 0.02] = rng.choice(SPECIAL, 1)[0] if rng.random() < 0.5 else F32(0)
    c0[:, 3] = extra
    sc = 2.0 ** rng.uniform(-4, 3, (NPIX, 1)) / max(dims[:2])
    gx = (rng.normal(0, 1, (NPIX, 3)) * sc).astype(F32)
    gy = (rng.normal(0, 1, (NPIX, 3)) * sc).astype(F32)
    if target != "3d":
        gx[:, 2] = gy[:, 2] = 0
    q = np.where(rng.random(NPIX) < 0.4, F32(1), rng.uniform(0.25, 3, NPIX) * rng.choice([-1, 1], NPIX)).astype(F32)
    q[:8] = [0, -0.0, np.inf, np.nan, -1, 1e-40, 3, 0.1]
    c1[:, :3], c2[:, :3], c1[:, 3] = gx, gy, q
    ref = None
    if shadow is not None:                    # the reference: around and at the stored depths
        ref = rng.uniform(-0.1, 1.1, NPIX).astype(F32)
        sel = rng.random(NPIX) < 0.5
        ref[sel] = rng.choice(mt.levels[0][..., 0].ravel(), sel.sum())
        ref[rng.random(NPIX) < 0.03] = np.nan
        P[:, 2] = ref
        c0[:, 2] = ref
    offs = random_offsets(rng, dimo)
    exprs = [lookup_expr(op, target, dimo, glsl_ivec(o, dimo), shadow=shadow is not None) for o in offs]
    got = render(("sampler2DShadow" if shadow is not None else
                  {"i4": "isampler", "u4": "usampler"}.get(mt.dtype, "sampler") + SAMPLER_TYPE[target][7:]),
                 [f"ivec4({e})" if int_out else e for e in exprs], [c0, c1, c2], tex, smp_gl, int_out=int_out)
    kind = {"off": "tex", "offb": "txb", "lod": "txl", "grad": "txd", "proj": "tex", "projlod": "txl",
            "projgrad": "txd"}[op]
    for o, g in zip(offs, got):
        def pred(mt=mt, smp=smp, P=P, o=o, kind=kind, op=op, q=q, ref=ref):
            PP, rr = P, ref
            if op.startswith("proj"):
                PP = P.copy()
                if shadow is not None:             # textureProj(sampler2DShadow, vec4): s, t and ref / q
                    PP[:, :3] = project(P, q[:, None])
                    rr = PP[:, 2]
                elif target == "2d":
                    PP[:, :2] = project(P[:, :2], q[:, None])
                else:
                    PP[:, :3] = project(P, q[:, None])
            return sample(mt, smp, PP, o, op=kind, W=RW, H=RH, lod=extra, bias=extra, dPdx=gx, dPdy=gy, ref=rr)
        t = set(tags) | {"proj" if op.startswith("proj") else "noproj", op}
        if mt.nlev > 1:
            t.add("mip")
        record(rows, group, t, pred, g, chans=1 if shadow is not None else 4)


def suite_filtered(rng, rows, quick, target):
    if target == "2d":
        plan = ([((8, 8), ("f1", "f4", "f2")), ((5, 3), ("f1", "f4", "f2")), ((1, 7), ("f1", "f4")),
                 ((7, 1), ("f1", "f4")), ((16, 4), ("f1", "f4")), ((1, 1), ("f4",))] if not quick else
                [((5, 3), ("f1", "f4", "f2")), ((8, 8), ("f1", "f4"))])
    elif target == "2darray":
        plan = [((8, 8, 3), ("f1", "f4")), ((5, 3, 4), ("f1", "f4")), ((1, 6, 2), ("f1", "f4"))] if not quick else \
            [((5, 3, 4), ("f1", "f4"))]
    else:
        plan = [((4, 4, 4), ("f1", "f4")), ((5, 3, 6), ("f1", "f4")), ((1, 2, 7), ("f1", "f4"))] if not quick else \
            [((5, 3, 6), ("f1", "f4"))]
    group = {"2d": "sampler2D", "2darray": "sampler2DArray", "3d": "sampler3D"}[target]
    wraps = ["repeat", "clamp_edge", "clamp_border", "mirror"]
    for size, dts in plan:
        dims = tuple(size) + (1,) * (3 - len(size))
        for dt in dts:
            nfil = 3 if not quick else 2
            fidx = [0, 1] + list(rng.choice(np.arange(2, len(FILTERS)), nfil - 2 + 1, replace=False))
            for fi in fidx[:nfil + (0 if quick else 1)]:
                mn, mg, mip = FILTERS[fi]
                mipm = mip != "none" and max(dims[:2] if target != "3d" else dims) > 1
                if mip != "none" and not mipm:
                    continue
                tex, mt = make_texture(rng, target, size, dt, mipm)
                for wmode in wraps:
                    if mipm and wmode in ("clamp_border", "mirror") and rng.random() < 0.5:
                        continue
                    w3 = [wmode] * 3
                    if rng.random() < 0.25:                  # mixed per axis
                        w3 = list(rng.choice(wraps, 3))
                    border = tuple(rng.uniform(-2, 2, 4).astype(F32).tolist())
                    bv = np.array(border, F32) if dt != "f1" else minps(maxps(np.array(border, F32), ZERO), ONE)
                    smp_gl = make_sampler(mn, mg, mip, w3, border=border)
                    smp = dict(min=mn, mag=mg, mip=mip, wrap=tuple(w3), border_v=bv)
                    ops = OPS[target]
                    nops = 2
                    chosen = ["off"] + list(rng.choice(ops[1:], nops - 1, replace=False))
                    path = ("aos" if dt == "f1" and all(w in ("repeat", "clamp_edge") for w in
                                                           w3[:3 if target == "3d" else 2]) else "soa")
                    tags = {target, dt, path, *w3[:3 if target == "3d" else 2],
                            "lin" if "linear" in (mn, mg) else "near"}
                    for op in chosen:
                        run_lookups(rng, rows, f"{group} {dt} ({'8-bit AoS' if path == 'aos' else 'float SoA'})",
                                    tags, target, tex, mt, smp_gl, smp, op, quick)
                    smp_gl.release()
                tex.release()


FUNCS = {"<=": lambda a, b: a <= b, "<": lambda a, b: a < b, ">=": lambda a, b: a >= b, ">": lambda a, b: a > b,
         "==": lambda a, b: a == b, "!=": lambda a, b: ~(a == b)}
Z24_SCALE = F32(1.0 / 16777215.0)


def suite_shadow(rng, rows, quick):
    c = context()
    for (TW, TH) in (((8, 8), (5, 3), (1, 4)) if not quick else ((5, 3),)):
        d = rng.uniform(0, 1, TW * TH).astype(F32)
        tex = c.depth_texture((TW, TH), d.tobytes())
        dc = np.clip(d, 0, 1)
        z = np.trunc((dc * F32(16777215.0)).astype(F32)).astype(np.int64)    # _mesa_unpack_depth_span
        zf = (z.astype(F32) * Z24_SCALE).astype(F32)
        img = np.zeros((1, TH, TW, 4), F32)
        img[0, ..., 0] = zf.reshape(TH, TW)
        img[..., 3] = 1
        mt = Tex("2d", [img], "z24", depth=True)
        for filt in ("nearest", "linear"):
            for wmode in ("repeat", "clamp_edge", "clamp_border"):
                fn = str(rng.choice(list(FUNCS)))
                border = tuple(rng.uniform(0, 1, 4).astype(F32).tolist())
                smp_gl = make_sampler(filt, filt, "none", [wmode] * 3, border=border, compare=fn)
                smp = dict(min=filt, mag=filt, mip="none", wrap=(wmode,) * 3,
                           compare=lambda a, b, f=FUNCS[fn]: f(daz(a), daz(b)),
                           border_v=np.clip(np.array(border, F32), 0, 1))
                for op in (["off"] + list(rng.choice(["offb", "proj", "lod", "grad", "projgrad", "projlod"], 2, replace=False))
                           if not quick else ("off", "proj")):
                    run_lookups(rng, rows, "sampler2DShadow (depth_texture, Z24)", {"shadow", filt, wmode},
                                "2d", tex, mt, smp_gl, smp, op, quick, shadow=fn)
                smp_gl.release()
        tex.release()


def suite_integer(rng, rows, quick):
    for dt in ("i4", "u4"):
        for size in (((5, 3), (8, 8), (1, 6)) if not quick else ((5, 3),)):
            tex, mt = make_texture(rng, "2d", size, dt, False)
            for wmode in ("repeat", "clamp_edge"):
                smp_gl = make_sampler("nearest", "nearest", "none", [wmode] * 3)
                smp = dict(min="nearest", mag="nearest", mip="none", wrap=(wmode,) * 3, border_v=np.zeros(4, F32))
                for op in ("off", "lod", "proj"):
                    run_lookups(rng, rows, f"isampler2D / usampler2D ({dt}), NEAREST", {"int", dt, wmode},
                                "2d", tex, mt, smp_gl, smp, op, quick, int_out=True)
                smp_gl.release()
            tex.release()


def suite_fetch(rng, rows, quick):
    for target, size in ((("2d", (5, 3)), ("2d", (16, 8)), ("2darray", (6, 5, 3)), ("3d", (6, 5, 9)),
                          ("3d", (4, 4, 4))) if not quick else (("2d", (5, 3)), ("3d", (6, 5, 9)))):
        for dt in ("f4", "f1", "i4"):
            for mipm in (False, True):
                if dt == "i4" and mipm:
                    continue
                tex, mt = make_texture(rng, target, size, dt, mipm)
                smp_gl = make_sampler("nearest", "nearest", "nearest" if mipm else "none", ["repeat"] * 3)
                dims = (mt.w0, mt.h0, mt.z0)
                dimo = 3 if target == "3d" else 2
                P = np.stack([rng.integers(-40, dims[0] + 40, NPIX), rng.integers(-40, dims[1] + 40, NPIX),
                              rng.integers(-3, dims[2] + 3, NPIX), rng.integers(-1, mt.nlev + 1, NPIX)],
                             1).astype(np.int32)
                P[:4, 0] = [2 ** 31 - 1, -2 ** 31, 2 ** 31 - 20, -2 ** 31 + 20]
                offs = random_offsets(rng, dimo)
                cx = {"2d": "ivec2(floatBitsToInt(c0.xy))", "2darray": "ivec3(floatBitsToInt(c0.xyz))",
                      "3d": "ivec3(floatBitsToInt(c0.xyz))"}[target]
                exprs = [f"texelFetchOffset(tex, {cx}, floatBitsToInt(c0.w), {glsl_ivec(o, dimo)})" for o in offs]
                st = {"i4": "isampler"}.get(dt, "sampler") + SAMPLER_TYPE[target][7:]
                got = render(st, [f"ivec4({e})" if dt == "i4" else e for e in exprs], [P.view(F32)], tex, smp_gl,
                             int_out=dt == "i4")
                for o, g in zip(offs, got):
                    record(rows, "texelFetchOffset: 2D / 2D array / 3D, f4 f1 i4, +- mipmaps",
                           {"fetch", target, dt},
                           lambda mt=mt, P=P, o=o: fetch_model(mt, P[:, :3], P[:, 3], o), g)
                smp_gl.release()
                tex.release()


def suite_out_of_range(rng, rows, quick):
    """Offsets outside [-32, 31] compile (no range check in Mesa's GLSL compiler) and follow the same rules."""
    for dt, path in (("f1", "aos"), ("f4", "soa")):
        tex, mt = make_texture(rng, "2d", (5, 3), dt, False)
        for (mn, mg, mip) in FILTERS[:2]:
            for wmode in ("repeat", "clamp_edge", "clamp_border"):
                smp_gl = make_sampler(mn, mg, mip, [wmode] * 3, border=(0.25, 0.5, 0.75, 1.0))
                bv = np.array((0.25, 0.5, 0.75, 1.0), F32)
                smp = dict(min=mn, mag=mg, mip=mip, wrap=(wmode,) * 3, border_v=bv)
                P = coords(rng, (5, 3, 1), False, 1)
                c0 = np.zeros((NPIX, 4), F32); c0[:, :3] = P
                offs = [(100, -77, 0), (-1000, 5, 0), (2 ** 20, 3, 0), (-(2 ** 24) - 1, 2 ** 24 + 1, 0)]
                got = render("sampler2D", [f"textureOffset(tex, c0.xy, ivec2({o[0]}, {o[1]}))" for o in offs],
                             [c0], tex, smp_gl)
                p2 = "aos" if wmode != "clamp_border" and dt == "f1" else "soa"
                for o, g in zip(offs, got):
                    record(rows, "offsets outside [-32, 31] (compile; same rules)", {"oor", p2},
                           lambda mt=mt, smp=smp, P=P, o=o: sample(mt, smp, P, o, W=RW, H=RH), g)
                smp_gl.release()
        tex.release()


def limits():
    c = context()
    lib = gl()
    v = ctypes.c_int()
    lib.glGetIntegerv(0x8904, ctypes.byref(v)); mn = v.value
    lib.glGetIntegerv(0x8905, ctypes.byref(v)); mx = v.value
    fs = ("#version 330\nuniform sampler2D tex;\nuniform int k;\nout vec4 color;\n"
          "void main() { color = textureOffset(tex, vec2(0.5), ivec2(k, 0)); }\n")
    try:
        c.program(vertex_shader=VS, fragment_shader=fs)
        nonconst = "compiles"
    except Exception as e:
        nonconst = [ln.strip() for ln in str(e).splitlines() if "error" in ln][0]
    print(f"renderer: {c.info['GL_RENDERER']}; GL_MIN_PROGRAM_TEXEL_OFFSET = {mn}, GL_MAX_PROGRAM_TEXEL_OFFSET = {mx} "
          f"(ctx.info: {c.info.get('GL_MIN_PROGRAM_TEXEL_OFFSET')}, {c.info.get('GL_MAX_PROGRAM_TEXEL_OFFSET')})")
    print(f"non-constant offset: {nonconst}")


ABLATIONS = [
    ("offset ignored (sanity check of the harness)", dict(rule="ignore"), {"2d", "2darray", "3d", "shadow", "int", "oor"}),
    ("offset as u + off/n (normalized) for every wrap (nir_lower_tex-style)", dict(rule="norm_all"), {"2d", "2darray", "3d", "shadow", "int", "oor"}),
    ("offset added in float (u*n + off) also for NEAREST REPEAT-pot / BORDER", dict(rule="float_all"), {"2d", "2darray", "3d", "shadow", "int", "oor"}),
    ("offset added as int to the wrapped-axis integer for every wrap", dict(rule="int_all"), {"2d", "2darray", "3d", "shadow", "int", "oor"}),
    ("CLAMP_TO_EDGE LINEAR: offset added after the clamp to n", dict(edge="add_after_clamp"), {"clamp_edge"}),
    ("an offset sends f1 to the float SoA path", dict(aos="soa"), {"aos"}),
    ("offset in base-level texels (u + off/size0) on mip levels", dict(level="base"), {"mip"}),
    ("texelFetchOffset: offset coordinate clamped to the edge (not 0 outside)", dict(fetch="clamp"), {"fetch"}),
    ("texelFetchOffset: bounds tested before the offset is added", dict(fetch="before"), {"fetch"}),
    ("textureProj*Offset divides by q (not * (1/q))", dict(proj="div"), {"proj"}),
]


ABLATION_STRIDE = 3      # the ablations re-predict every 3rd draw's lookups (all texelFetch / out-of-range ones)


def main():
    quick = "--quick" in sys.argv
    rng = np.random.default_rng(20260301)
    t0 = time.time()
    limits()
    rows = {}
    suite_filtered(rng, rows, quick, "2d")
    suite_filtered(rng, rows, quick, "2darray")
    suite_filtered(rng, rows, quick, "3d")
    suite_shadow(rng, rows, quick)
    suite_integer(rng, rows, quick)
    suite_fetch(rng, rows, quick)
    suite_out_of_range(rng, rows, quick)
    t1 = time.time()
    print()
    print(f"| {'lookups (4 offsets per draw)':<66} | draws x offsets | lookups | mismatches |")
    print(f"|{'-' * 68}|----------------:|--------:|-----------:|")
    tl = tb = 0
    for g, (nc, nl, nb) in rows.items():
        print(f"| {g:<66} | {nc:>15} | {nl:>7} | {nb:>10} |")
        tl += nl
        tb += nb
    print(f"| {'total':<66} |                 | {tl:>7} | {tb:>10} |")
    print()
    print(f"| {'ablation (same measured lookups, one rule changed)':<74} | lookups | mismatches |")
    print(f"|{'-' * 76}|--------:|-----------:|")
    for name, change, tags in ABLATIONS:
        OPT.clear(); OPT.update(DEFAULT_OPT); OPT.update(change)
        nl = nb = 0
        for i, (etags, pred, got, chans) in enumerate(ENTRIES):
            if etags & tags and (i % ABLATION_STRIDE == 0 or "fetch" in etags or "oor" in etags):
                nl += got.shape[0]
                nb += nbad(got, pred(), chans)
        print(f"| {name:<74} | {nl:>7} | {nb:>10} |")
    OPT.clear(); OPT.update(DEFAULT_OPT)
    print(f"\n(measuring {t1 - t0:.0f} s, ablations {time.time() - t1:.0f} s)")
    return 0 if tb == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
