"""Model of Mesa 22.3.6 llvmpipe's float ("SoA") texture sampling path, plus texelFetch and
textureSize, for 2D textures with normalized coordinates. It is checked bit-exactly against
llvmpipe.

Standalone: numpy + moderngl only (headless EGL, llvmpipe). Running it renders every
configuration on llvmpipe and prints the agreement table and the ablation table:

    python sampling_soa.py            # full table (10,240 coordinates per configuration)
    python sampling_soa.py --quick    # fewer configurations

Source: src/gallium/auxiliary/gallivm/lp_bld_sample_soa.c, lp_bld_sample.c, lp_bld_arit.c,
lp_bld_format_soa.c (Debian tag mesa-22.3.6-1+deb12u1). See notes/llvmpipe-sampling-soa.md for
the citations and the step-by-step algorithms.
"""
from __future__ import annotations

import ctypes
import json
import os
import subprocess
import sys

import numpy as np

F32 = np.float32
I32 = np.int32
INT_MIN = np.int32(-2 ** 31)
TINY = F32(2.0 ** -126)
HALF = F32(0.5)
ONE = F32(1.0)
MAX_FRACT = F32(1.0 - 2.0 ** -24)          # clamp_fract() in lp_bld_arit.c: 0x3F7FFFFF
RCP255 = F32(1.0 / 255.0)                  # lp_build_unsigned_norm_to_float: 0x3B808081

# Switches used only by the ablation table (the real model has them all at their defaults).
OPT = dict(daz=True, fused=True, xy_order=True, emulated_nearest=True, vector="stamp",
           rho_tl_even_row=True, lod_unordered=True, unorm="mul_rcp", size_lod="element0")


# =============================================================================================
# float32 / x86 primitives.  llvmpipe's raster threads run with MXCSR DAZ|FTZ
# (drivers/llvmpipe/lp_rast.c util_fpstate_set_denorms_to_zero): denormal inputs read as signed
# zero, denormal results are flushed to signed zero.  No op is contracted except
# lp_build_mad = llvm.fmuladd, which is a true FMA on this CPU.
# =============================================================================================
def daz(x):
    x = np.asarray(x, F32)
    if not OPT["daz"]:
        return x
    return np.where((np.abs(x) < TINY) & (x != 0), np.copysign(F32(0), x), x).astype(F32)


ftz = daz


def mul(a, b):
    with np.errstate(all="ignore"):
        return ftz(daz(a) * daz(b))


def add(a, b):
    with np.errstate(all="ignore"):
        return ftz(daz(a) + daz(b))


def sub(a, b):
    with np.errstate(all="ignore"):
        return ftz(daz(a) - daz(b))


def fma(a, b, c):
    """a*b + c with one float32 rounding (round-to-odd in float64, then to float32)."""
    a, b, c = daz(a), daz(b), daz(c)
    with np.errstate(all="ignore"):
        p = a.astype(np.float64) * b.astype(np.float64)          # exact
        cd = c.astype(np.float64)
        s = p + cd
        bp = s - p
        e = (p - (s - bp)) + (cd - bp)                            # TwoSum: exact error
        even = (s.view(np.int64) & 1) == 0
        fix = (e != 0) & even & np.isfinite(s)
        s = np.where(fix, np.nextafter(s, np.where(e > 0, np.inf, -np.inf)), s)
        return ftz(s.astype(F32))


def floor(a):                       # roundps(FLOOR)
    return np.floor(daz(a)).astype(F32)


def round_even(a):                  # roundps(NEAREST), ties to even
    return np.rint(daz(a)).astype(F32)


def minps(a, b):                    # x86 minps(a, b) = a < b ? a : b  (a NaN -> b)
    a, b = daz(a), daz(b)
    return np.where(a < b, a, b).astype(F32)


def maxps(a, b):                    # x86 maxps(a, b) = a > b ? a : b  (a NaN -> b)
    a, b = daz(a), daz(b)
    return np.where(a > b, a, b).astype(F32)


def fptosi(a):                      # cvttps2dq: NaN, |a| >= 2^31 -> 0x80000000
    a = np.asarray(a, F32)
    with np.errstate(all="ignore"):
        ok = np.isfinite(a) & (a < F32(2.0 ** 31)) & (a >= F32(-2.0 ** 31))
        t = np.where(ok, np.trunc(np.where(ok, a, 0)), 0).astype(np.int64)
    return np.where(ok, t, INT_MIN).astype(I32)


def iadd(a, b):                     # int32 add with wrap-around
    return ((np.asarray(a, np.int64) + b + 2 ** 31) % 2 ** 32 - 2 ** 31).astype(I32)


def gt_unordered(a, b):             # lp_build_cmp(PIPE_FUNC_GREATER): UGT, NaN -> true
    a, b = daz(a), daz(b)
    if not OPT["lod_unordered"]:
        return a > b
    return ~(a <= b)


# =============================================================================================
# Wrap modes: lp_bld_sample_soa.c lp_build_sample_wrap_nearest (l.686) / _wrap_linear (l.319)
# =============================================================================================
def mirror(u):
    """lp_build_coord_mirror(posOnly=TRUE), l.236: 2*(u/2 - round(u/2)), abs, max(.,0)."""
    c = mul(u, HALF)
    fr = sub(c, round_even(c))
    c = np.abs(add(fr, fr)).astype(F32)
    return maxps(c, F32(0))


def wrap_nearest(u, n, pot, mode):
    """-> (integer texel coordinate, border mask or None)."""
    nf = F32(n)
    if mode == "repeat":
        if pot:                                                   # ifloor(u*n) & (n-1)
            return fptosi(floor(mul(u, nf))) & I32(n - 1), None
        f = minps(sub(u, floor(u)), MAX_FRACT)                    # lp_build_fract_safe
        return fptosi(mul(f, nf)), None                           # itrunc(fract*n)
    if mode == "clamp_edge":
        i = fptosi(mul(u, nf))                                    # itrunc, not floor
        return np.maximum(np.minimum(i, I32(n - 1)), I32(0)).astype(I32), None
    if mode == "clamp_border":
        i = fptosi(floor(mul(u, nf)))
        return i, (i < 0) | (i >= n)
    if mode == "mirror":
        i = fptosi(mul(mirror(u), nf))
        return np.minimum(i, I32(n - 1)).astype(I32), None
    raise ValueError(mode)


def ifloor_fract(c):                 # lp_build_ifloor_fract (arch rounding): floor, c-floor
    fl = floor(c)
    return fptosi(fl), sub(c, fl)


def wrap_linear(u, n, pot, mode):
    """-> (x0, x1, weight, border mask of x0 or None, border mask of x1 or None)."""
    nf = F32(n)
    nm1 = I32(n - 1)
    b0 = b1 = None
    if mode == "repeat":
        if pot:
            x0, w = ifloor_fract(sub(mul(u, nf), HALF))
            x1 = iadd(x0, 1) & nm1
            x0 = x0 & nm1
        else:                                                     # lp_build_coord_repeat_npot_linear
            f = sub(u, floor(u))                                  # plain fract (may be 1.0)
            c = sub(mul(f, nf), HALF)
            neg = ~(daz(c) >= 0)                                  # unordered c < 0 (NaN -> true)
            x0, w = ifloor_fract(c)
            x0 = np.where(neg, nm1, x0).astype(I32)
            x1 = np.where(x0 != nm1, iadd(x0, 1), I32(0)).astype(I32)
    elif mode == "clamp_edge":
        c = minps(mul(u, nf), nf)                                 # NaN -> n
        c = maxps(sub(c, HALF), F32(0))
        x0, w = ifloor_fract(c)
        x1 = np.minimum(iadd(x0, 1), nm1).astype(I32)
    elif mode == "clamp_border":
        x0, w = ifloor_fract(sub(mul(u, nf), HALF))
        x1 = iadd(x0, 1)
        b0 = (x0 < 0) | (x0 >= n)
        b1 = (x1 < 0) | (x1 >= n)
    elif mode == "mirror":
        x0, w = ifloor_fract(sub(mul(mirror(u), nf), HALF))
        x1 = np.minimum(iadd(x0, 1), nm1).astype(I32)
        x0 = np.maximum(x0, I32(0)).astype(I32)
    else:
        raise ValueError(mode)
    return x0, x1, w, b0, b1


# =============================================================================================
# Texture contents and border colour
# =============================================================================================
class Tex:
    """levels[k]: (h, w, 4) decoded texels (float32, or int64 for integer formats); channels
    the GL format lacks hold the format-swizzle constants 0 / 1."""

    def __init__(self, levels, kind, bits, comps):
        self.levels, self.kind, self.bits, self.comps = levels, kind, bits, comps
        self.h, self.w = levels[0].shape[:2]

    @property
    def is_int(self):
        return self.kind in ("uint", "sint")


def decode(raw, dtype, comps):
    """moderngl data (h, w, comps) of dtype -> (kind, bits, (h, w, 4) texels) as the SoA fetch
    returns them (lp_bld_format_soa.c lp_build_extract_soa_chan)."""
    if dtype == "f1":
        if OPT["unorm"] == "mul_rcp":
            v = raw.astype(F32) * RCP255                          # sitofp, fmul by f32(1/255)
        else:
            v = (raw.astype(np.float64) / 255.0).astype(F32)      # (ablation: exact u/255)
        kind = "unorm8"
    elif dtype == "f2":
        v = raw.astype(np.float16).astype(F32)                    # exact half -> float
        kind = "half"
    elif dtype == "f4":
        v = raw.astype(F32)
        kind = "float"
    else:
        v = raw.astype(np.int64)                                   # zero / sign extended
        kind = "uint" if dtype[0] == "u" else "sint"
    out = np.zeros(raw.shape[:2] + (4,), v.dtype)
    out[..., :comps] = v
    if comps < 4:
        out[..., 3] = 1
    return kind, {"1": 8, "2": 16, "4": 32}[dtype[1]], out


def border_value(tex, border):
    """lp_build_clamp_border_color (lp_bld_sample_soa.c l.2729) on the 4 floats moderngl passes
    with glSamplerParameterfv: unorm -> min(max(b, 0), 1) (NaN -> 0); float/half formats ->
    unchanged (no half rounding, NaN/Inf kept); integer formats -> the float's BITS, clamped
    to the channel range for 8/16-bit channels."""
    b = np.asarray(border, F32).copy()
    if tex.kind == "unorm8":
        return minps(maxps(b, F32(0)), ONE)
    if tex.kind == "uint":
        u = b.view(np.uint32).astype(np.int64)
        if tex.bits < 32:
            u = np.minimum(u, 2 ** tex.bits - 1)
        return u.astype(np.uint32).view(I32).astype(np.int64)
    if tex.kind == "sint":
        i = b.view(I32).astype(np.int64)
        if tex.bits < 32:
            i = np.minimum(np.maximum(i, -2 ** (tex.bits - 1)), 2 ** (tex.bits - 1) - 1)
        return i
    return b


def fetch(tex, x, y, bmask, border, level=0):
    """lp_build_sample_texel_soa (l.78): fetch, then select the border colour where the
    (x, y) is outside the level (only on axes whose wrap mode uses the border)."""
    img = tex.levels[level]
    h, w = img.shape[:2]
    if bmask is not None:
        x = np.where(bmask, 0, x)
        y = np.where(bmask, 0, y)
    t = img[np.clip(y, 0, h - 1), np.clip(x, 0, w - 1)]
    if bmask is not None:
        bv = border_value(tex, border).astype(t.dtype)
        t = np.where(bmask[:, None], bv[None, :], t)
    return t


def lerp(w, v0, v1):
    """lp_build_lerp (lp_bld_arit.c l.1300/1410) on floats: fmuladd(w, v1 - v0, v0)."""
    if OPT["fused"]:
        return fma(w, sub(v1, v0), v0)
    return add(mul(w, sub(v1, v0)), v0)                           # (ablation: two roundings)


def _or(a, b):
    return b if a is None else a if b is None else a | b


def is_pot(n):
    return (n & (n - 1)) == 0


def sample_nearest(tex, s, t, ws, wt, border):
    x, bx = wrap_nearest(s, tex.w, is_pot(tex.w), ws)
    y, by = wrap_nearest(t, tex.h, is_pot(tex.h), wt)
    return fetch(tex, x, y, _or(bx, by), border)


def sample_linear(tex, s, t, ws, wt, border, linear_mask=None):
    """lp_build_sample_image_linear (l.1009) + lp_build_lerp_2d: x first, then y."""
    x0, x1, fs, bx0, bx1 = wrap_linear(s, tex.w, is_pot(tex.w), ws)
    y0, y1, ft, by0, by1 = wrap_linear(t, tex.h, is_pot(tex.h), wt)
    if linear_mask is not None and OPT["emulated_nearest"]:
        # l.1510: pixels wanting NEAREST get weight (fpart > 0.5 unordered) ? 1 : 0
        fs = np.where(linear_mask, fs, np.where(gt_unordered(fs, HALF), ONE, F32(0))).astype(F32)
        ft = np.where(linear_mask, ft, np.where(gt_unordered(ft, HALF), ONE, F32(0))).astype(F32)
    t00 = fetch(tex, x0, y0, _or(bx0, by0), border)
    t01 = fetch(tex, x1, y0, _or(bx1, by0), border)
    t10 = fetch(tex, x0, y1, _or(bx0, by1), border)
    t11 = fetch(tex, x1, y1, _or(bx1, by1), border)
    fs, ft = fs[:, None], ft[:, None]
    if OPT["xy_order"]:
        return lerp(ft, lerp(fs, t00, t01), lerp(fs, t10, t11))
    return lerp(fs, lerp(ft, t00, t10), lerp(ft, t01, t11))       # (ablation: y first)


# =============================================================================================
# Which pixels share an 8-wide vector / a quad (lp_state_fs.c generate_fragment: a 4x4 stamp is
# shaded as two vectors, rows 0-1 and rows 2-3, quads "01, 23"; element order TL TR BL BR).
# =============================================================================================
def vector_ids(width, height):
    yy, xx = np.mgrid[0:height, 0:width]
    if OPT["vector"] == "stamp":
        vec = (yy // 2) * (width // 4) + (xx // 4)
    else:                                                          # (ablation: 8 pixels in a row)
        vec = yy * (width // 8) + (xx // 8)
    return vec.ravel()


def any_per_group(mask, group):
    g = np.zeros(group.max() + 1, bool)
    np.logical_or.at(g, group, mask)
    return g[group]


def rho_positive(tex, s, t, width, height):
    """Implicit-lod min/mag decision, one per quad (lp_bld_sample.c lp_build_rho l.336, no_rho_opt
    branch, lp_build_packed_ddx_ddy_twocoord): rho^2 = max(dsdx^2 + dtdx^2, dsdy^2 + dtdy^2),
    ds.. = (s_TR - s_TL) * W etc.; minified iff rho^2 > 1 (unordered)."""
    S, T = s.reshape(height, width), t.reshape(height, width)
    r0 = 0 if OPT["rho_tl_even_row"] else 1
    tl_s, tr_s, bl_s = S[r0::2, 0::2], S[r0::2, 1::2], S[1 - r0::2, 0::2]
    tl_t, tr_t, bl_t = T[r0::2, 0::2], T[r0::2, 1::2], T[1 - r0::2, 0::2]
    Wf, Hf = F32(tex.w), F32(tex.h)
    dsdx, dsdy = mul(sub(tr_s, tl_s), Wf), mul(sub(bl_s, tl_s), Wf)
    dtdx, dtdy = mul(sub(tr_t, tl_t), Hf), mul(sub(bl_t, tl_t), Hf)
    rx = add(mul(dsdx, dsdx), mul(dtdx, dtdx))
    ry = add(mul(dsdy, dsdy), mul(dtdy, dtdy))
    pos = gt_unordered(maxps(rx, ry), ONE)
    return np.repeat(np.repeat(pos, 2, axis=0), 2, axis=1).ravel()


def view_swizzle(tex, res):
    """st sampler-view swizzle from the GL base format, applied after filtering
    (apply_sampler_swizzle, lp_bld_sample_soa.c l.3996): R -> (r,0,0,1), RG -> (r,g,0,1),
    RGB -> (r,g,b,1)."""
    res = res.copy()
    for ch in range(tex.comps, 4):
        res[:, ch] = 1 if ch == 3 else 0
    return res


FALLBACK = None


def sample(tex, s, t, smp, width, height, lod=None, op="tex"):
    """texture() (op 'tex') or textureLod() (op 'txl') on a texture without mipmaps.
    s, t, lod: float32 per pixel of a width x height render, row-major from gl_FragCoord.y = 0.5."""
    s, t = np.asarray(s, F32), np.asarray(t, F32)
    ws, wt, mn, mg = smp["wrap_s"], smp["wrap_t"], smp["min"], smp["mag"]
    border = smp.get("border", (0, 0, 0, 0))
    if tex.is_int and (mn != "nearest" or mg != "nearest"):
        # texture incomplete (main/texobj.h _mesa_is_texture_complete): Mesa samples its 1x1
        # RGBA8 fallback texture (0,0,0,255) with this sampler; the shader gets float bits.
        # With REPEAT / CLAMP_TO_EDGE that RGBA8 texture takes the AoS path: constant (0,0,0,1).
        fb = Tex([np.array([[[0, 0, 0, 1]]], F32)], "unorm8", 8, 4)
        if {ws, wt} <= {"repeat", "clamp_edge"}:
            r = np.tile(np.array([0, 0, 0, 1], F32), (s.size, 1))
        else:
            r = sample(fb, s, t, smp, width, height, lod, op)
        return r.astype(F32).view(I32).astype(np.int64)
    if mn == mg:                                                   # lod never computed
        r = sample_nearest(tex, s, t, ws, wt, border) if mn == "nearest" else \
            sample_linear(tex, s, t, ws, wt, border)
        return view_swizzle(tex, r)
    vec = vector_ids(width, height)
    if op == "txl":                                                # one lod per pixel
        lod_pos = gt_unordered(np.asarray(lod, F32), F32(0))
    else:                                                          # one lod per quad
        lod_pos = rho_positive(tex, s, t, width, height)
    linear_mask = lod_pos if mn == "linear" else ~lod_pos
    need_linear = any_per_group(linear_mask, vec)                  # lp_build_sample_general l.3055
    r_lin = sample_linear(tex, s, t, ws, wt, border, linear_mask=linear_mask)
    r_nea = sample_nearest(tex, s, t, ws, wt, border)
    if not OPT["emulated_nearest"]:                                # (ablation: true nearest)
        r_lin = np.where(linear_mask[:, None], r_lin, r_nea)
    return view_swizzle(tex, np.where(need_linear[:, None], r_lin, r_nea))


def texel_fetch(tex, x, y, lod):
    """lp_build_fetch_texel (l.3127): a level outside [0, last_level] or (x, y) outside that
    level returns zero, i.e. (0,0,0,1) after the view swizzle for 1-3 channel textures and
    (0,0,0,0) for RGBA."""
    x, y = np.asarray(x, np.int64), np.asarray(y, np.int64)
    lod = np.broadcast_to(np.asarray(lod, np.int64), x.shape)
    nlev = len(tex.levels)
    bad_lvl = (lod < 0) | (lod > nlev - 1)
    lvl = np.where(bad_lvl, 0, lod)
    res = np.zeros((x.size, 4), tex.levels[0].dtype)
    for k, img in enumerate(tex.levels):
        h, w = img.shape[:2]
        sel = lvl == k
        oob = sel & (bad_lvl | (x < 0) | (x >= w) | (y < 0) | (y >= h))
        ok = sel & ~oob
        res[ok] = img[y[ok], x[ok]]
        res[oob] = 0
    return view_swizzle(tex, res)


def texture_size(tex, lod):
    """lp_build_size_query_soa (l.4445): max(1, size >> lod), or (0, 0) when lod is outside
    [0, last_level]; the whole 8-pixel vector uses the lod of its element 0."""
    if lod < 0 or lod > len(tex.levels) - 1:
        return (0, 0)
    return (max(1, tex.w >> lod), max(1, tex.h >> lod))


# =============================================================================================
# Measurement on llvmpipe
# =============================================================================================
RW, RH = 128, 80                     # render size: 10,240 coordinates per configuration
NPIX = RW * RH
SIZES = [(1, 1), (2, 2), (3, 5), (16, 16), (7, 2)]
_ctx = None


def context():
    global _ctx
    if _ctx is None:
        import moderngl
        os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
        os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
        if os.path.exists("/usr/share/glvnd/egl_vendor.d/50_mesa.json"):
            os.environ.setdefault("__EGL_VENDOR_LIBRARY_FILENAMES",
                                  "/usr/share/glvnd/egl_vendor.d/50_mesa.json")
        _ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
        assert "llvmpipe" in _ctx.info["GL_RENDERER"], _ctx.info["GL_RENDERER"]
        _ctx.gc_mode = "auto"
    return _ctx


VS = "#version 330\nin vec2 pos;\nvoid main() { gl_Position = vec4(pos, 0.0, 1.0); }\n"
_progs = {}


def _gs(dtype):
    return {"i": "isampler2D", "u": "usampler2D"}.get(dtype[0], "sampler2D")


def _gv(dtype):
    return {"i": "ivec4", "u": "uvec4"}.get(dtype[0], "vec4")


def fs_source(dtype, op):
    body = {
        "tex": "color = texture(tex, c.xy);",
        "txl": "color = textureLod(tex, c.xy, c.z);",
        "fetch": "color = texelFetch(tex, ivec2(floatBitsToInt(c.x), floatBitsToInt(c.y)), "
                 "floatBitsToInt(c.z));",
        "size": "color = ivec4(textureSize(tex, floatBitsToInt(c.x)), 0, 0);",
    }[op]
    out = "ivec4" if op == "size" else _gv(dtype)
    return (f"#version 330\nuniform sampler2D coords;\nuniform {_gs(dtype)} tex;\nout {out} color;\n"
            f"void main() {{\n    vec4 c = texelFetch(coords, ivec2(gl_FragCoord.xy), 0);\n"
            f"    {body}\n}}\n")


def render(dtype, op, coords, tex, sampler=None):
    import moderngl
    c = context()
    key = (dtype[0] if dtype[0] in "iu" else "f", op)
    if key not in _progs:
        prog = c.program(vertex_shader=VS, fragment_shader=fs_source(dtype, op))
        vbo = c.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], F32).tobytes())
        _progs[key] = (prog, vbo, c.vertex_array(prog, [(vbo, "2f", "pos")]))
    prog, _, vao = _progs[key]
    odt = "i4" if op == "size" else {"i": "i4", "u": "u4"}.get(dtype[0], "f4")
    ctex = c.texture((RW, RH), 4, np.ascontiguousarray(coords, F32).tobytes(), dtype="f4")
    ctex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = c.texture((RW, RH), 4, dtype=odt)
    fbo = c.framebuffer([out])
    fbo.use()
    fbo.clear()
    ctex.use(0)
    tex.use(1)
    if sampler is not None:
        sampler.use(1)
    prog["coords"] = 0
    prog["tex"] = 1
    vao.render(moderngl.TRIANGLE_STRIP)
    res = np.frombuffer(fbo.read(components=4, dtype=odt), {"f4": F32, "i4": I32, "u4": np.uint32}[odt])
    if sampler is not None:
        c.clear_samplers(1, 2)
    fbo.release(), out.release(), ctex.release()
    return res.reshape(-1, 4).copy()


GL_WRAP = {"repeat": 0x2901, "clamp_edge": 0x812F, "clamp_border": 0x812D, "mirror": 0x8370}


def make_sampler(wrap_s, wrap_t, mn, mg, border):
    """moderngl.Sampler: border_color=... sets CLAMP_TO_BORDER on S, T, R (moderngl.cpp
    MGLSampler_set_border_color); repeat_x/y then set REPEAT / CLAMP_TO_EDGE per axis.
    MIRRORED_REPEAT has no moderngl setting: it is set with glSamplerParameteri via ctypes."""
    import moderngl
    c = context()
    f = {"linear": moderngl.LINEAR, "nearest": moderngl.NEAREST}
    if "mirror" in (wrap_s, wrap_t):
        s = c.sampler(filter=(f[mn], f[mg]))
        lib = ctypes.CDLL("libGL.so.1")
        lib.glSamplerParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
        lib.glSamplerParameterfv.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_float)]
        lib.glSamplerParameteri(s._glo, 0x2802, GL_WRAP[wrap_s])
        lib.glSamplerParameteri(s._glo, 0x2803, GL_WRAP[wrap_t])
        lib.glSamplerParameterfv(s._glo, 0x1004, (ctypes.c_float * 4)(*[float(v) for v in border]))
        return s
    s = c.sampler(border_color=tuple(float(v) for v in border), filter=(f[mn], f[mg]))
    for attr, w in (("repeat_x", wrap_s), ("repeat_y", wrap_t)):
        if w != "clamp_border":
            setattr(s, attr, w == "repeat")
    return s


# ------------------------------------------------------------------ random inputs
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 3.0,
                    1e-40, -1e-40, 1e-30, -1e-30, 1e10, -1e10, 3e9, -3e9, 2.0 ** 31, -2.0 ** 31,
                    2.0 ** 24, 2.0 ** 24 + 2, -2.0 ** 24, 1e38, -1e38, 0.99999994, 1.0000001,
                    -0.99999994, -1.0000001, 2.0 ** -24, -2.0 ** -24, 1e-7, -1e-7], F32)


def axis_values(n, size, rng):
    """60% uniform [-3, 3]; exact texel edges/centres k/(2n) and their one-ulp neighbours;
    specials (NaN, +-Inf, huge, denormal, ...); magnitudes 2^-30 .. 2^40."""
    kind = rng.random(n)
    v = rng.uniform(-3, 3, n).astype(F32)
    k = rng.integers(-6 * size, 6 * size + 1, n)
    grid = (k.astype(np.float64) / (2 * size)).astype(F32)
    sel = kind < 0.15
    v[sel] = grid[sel]
    sel = (kind >= 0.15) & (kind < 0.25)
    d = np.where(rng.random(n) < 0.5, np.inf, -np.inf).astype(F32)
    v[sel] = np.nextafter(grid[sel], d[sel])
    sel = (kind >= 0.25) & (kind < 0.3)
    v[sel] = k[sel].astype(F32) * (F32(1) / F32(2 * size))
    sel = (kind >= 0.3) & (kind < 0.36)
    v[sel] = SPECIAL[rng.integers(0, len(SPECIAL), sel.sum())]
    sel = (kind >= 0.36) & (kind < 0.4)
    v[sel] = (rng.choice([-1, 1], sel.sum()) * 2.0 ** rng.uniform(-30, 40, sel.sum())).astype(F32)
    return v


def gen_lod(rng):
    """Per-pixel lod: uniform [-3, 3], +-0, NaN, +-Inf, denormals; 40% of the 8-pixel vectors get
    one sign for all their pixels (all-min / all-mag vectors)."""
    kind = rng.random(NPIX)
    lod = rng.uniform(-3, 3, NPIX).astype(F32)
    lod[kind < 0.1] = 0.0
    lod[(kind >= 0.1) & (kind < 0.13)] = -0.0
    sp = np.array([np.nan, np.inf, -np.inf, 1e-40, -1e-40, 1e-30, -1e-30], F32)
    sel = (kind >= 0.13) & (kind < 0.18)
    lod[sel] = sp[rng.integers(0, len(sp), sel.sum())]
    blk = np.repeat(np.repeat(rng.random((RH // 2, RW // 4)) < 0.4, 2, 0), 4, 1).ravel()
    sgn = np.repeat(np.repeat(rng.choice([-1.0, 1.0], (RH // 2, RW // 4)), 2, 0), 4, 1).ravel()
    return np.where(blk, np.abs(lod) * sgn + sgn * 0.25, lod).astype(F32)


NPDT = {"f1": np.uint8, "f2": np.float16, "f4": F32, "u1": np.uint8, "u2": np.uint16,
        "u4": np.uint32, "i1": np.int8, "i2": np.int16, "i4": I32}


def texture_data(dtype, comps, tw, th, rng):
    shape = (th, tw, comps)
    if dtype == "f1":
        return rng.integers(0, 256, shape).astype(np.uint8)
    if dtype == "f2":                          # any finite half (denormals included) or [-2, 2]
        b = rng.integers(0, 65536, shape).astype(np.uint16)
        b = np.where(((b >> 10) & 0x1f) == 31, b & 0x83ff, b).astype(np.uint16)
        return np.where(rng.random(shape) < 0.5, rng.uniform(-2, 2, shape).astype(np.float16),
                        b.view(np.float16))
    if dtype == "f4":                          # 2^-20..2^20, +-0, float32 denormals, [-1, 1]
        v = (rng.choice([-1, 1], shape) * rng.uniform(1, 2, shape)
             * 2.0 ** rng.integers(-20, 21, shape)).astype(F32)
        r = rng.random(shape)
        v[r < 0.05] = 0.0
        v[(r >= 0.05) & (r < 0.08)] = -0.0
        m = (r >= 0.08) & (r < 0.11)
        v[m] = (rng.choice([-1, 1], m.sum()) * 2.0 ** rng.uniform(-149, -126, m.sum())).astype(F32)
        return np.where((r >= 0.11) & (r < 0.6), rng.uniform(-1, 1, shape).astype(F32), v)
    bits = {"1": 8, "2": 16, "4": 32}[dtype[1]]
    if dtype[0] == "u":
        return rng.integers(0, 2 ** bits, shape, dtype=np.uint64).astype(NPDT[dtype])
    return rng.integers(-2 ** (bits - 1), 2 ** (bits - 1), shape).astype(NPDT[dtype])


def mismatches(got, exp, is_int):
    """Pixels whose 4 channels differ in any bit (NaN payloads included)."""
    if is_int:
        e = exp.astype(np.int64).astype(np.uint32).view(I32) if exp.dtype != I32 else exp
        return int((got.view(I32) != e).any(axis=1).sum())
    return int((got.view(np.uint32) != exp.astype(F32).view(np.uint32)).any(axis=1).sum())


BORDERS = [(0.25, 0.6, 0.9, 0.4), (-0.5, 1.5, 0.3333, 2.0),
           (float("nan"), 0.1, float("inf"), -float("inf")),
           (1.0, -1.0, 300.5, 1e10), (-3.0, 2.0 ** -140, -1e-3, 7.0)]


def quad_coords(n, rng):
    """Coordinates with quad derivatives near the min/mag switch (rho^2 = 1): per 2x2 quad,
    TL = base, TR = base + dx, BL = base + dy, BR = anything; dx, dy ~ +-1.2/n, exact k/(4n),
    or 0; 0.5% NaN."""
    nq = (RH // 2, RW // 2)
    base = rng.uniform(-2, 2, nq)

    def step():
        d = rng.uniform(-1.2, 1.2, nq) / n
        m = rng.random(nq)
        d = np.where(m < 0.3, rng.integers(-5, 6, nq) / (4.0 * n), d)
        return np.where(m > 0.9, 0.0, d)
    dx, dy, dz = step(), step(), step()
    q = np.zeros((RH, RW))
    q[0::2, 0::2], q[0::2, 1::2] = base, base + dx
    q[1::2, 0::2], q[1::2, 1::2] = base + dy, base + dz
    q = q.astype(F32).ravel()
    q[rng.random(NPIX) < 0.005] = np.nan
    return q


def run_sample_cfg(dtype, comps, size, ws, wt, mn, mg, op, border, rng, cache=None, uv_mode="random"):
    """Render one configuration and return (pixels, mismatches) and, with cache, the inputs so
    ablations can be re-evaluated without rendering again."""
    import moderngl
    c = context()
    tw, th = size
    raw = texture_data(dtype, comps, tw, th, rng)
    tex = c.texture((tw, th), comps, raw.tobytes(), dtype=dtype)
    samp = None
    if "clamp_border" in (ws, wt) or "mirror" in (ws, wt):
        samp = make_sampler(ws, wt, mn, mg, border)
    else:
        f = {"linear": moderngl.LINEAR, "nearest": moderngl.NEAREST}
        tex.filter = (f[mn], f[mg])
        tex.repeat_x, tex.repeat_y = ws == "repeat", wt == "repeat"
    if uv_mode == "rho":
        uv = np.stack([quad_coords(tw, rng), quad_coords(th, rng)], axis=1)
    else:
        uv = np.stack([axis_values(NPIX, tw, rng), axis_values(NPIX, th, rng)], axis=1)
    lod = gen_lod(rng)
    coords = np.zeros((NPIX, 4), F32)
    coords[:, :2], coords[:, 2] = uv, lod
    got = render(dtype, op, coords, tex, samp)
    tex.release()
    if samp is not None:
        samp.release()
    kind, bits, dec = decode(raw, dtype, comps)
    T = Tex([dec], kind, bits, comps)
    smp = dict(wrap_s=ws, wrap_t=wt, min=mn, mag=mg, border=np.asarray(border, F32))
    exp = sample(T, uv[:, 0], uv[:, 1], smp, RW, RH, lod=lod, op=op)
    if cache is not None:
        cache.append((dtype, raw, comps, smp, uv, lod, op, got))
    return NPIX, mismatches(got, exp, dtype[0] in "iu")


def reeval(entry):
    dtype, raw, comps, smp, uv, lod, op, got = entry
    kind, bits, dec = decode(raw, dtype, comps)
    exp = sample(Tex([dec], kind, bits, comps), uv[:, 0], uv[:, 1], smp, RW, RH, lod=lod, op=op)
    return mismatches(got, exp, dtype[0] in "iu")


def suite_sampling(rng, quick, cache):
    """Rows: (group, configurations, pixels, mismatches)."""
    rows = {}
    wraps_all = [("repeat", "repeat"), ("clamp_edge", "clamp_edge"), ("clamp_border", "clamp_border"),
                 ("repeat", "clamp_border"), ("clamp_border", "clamp_edge"), ("mirror", "mirror"),
                 ("mirror", "clamp_border")]
    filters = [("nearest", "nearest", "tex"), ("linear", "linear", "tex"), ("linear", "linear", "txl"),
               ("linear", "nearest", "txl"), ("nearest", "linear", "txl"),
               ("linear", "nearest", "tex"), ("nearest", "linear", "tex")]
    sizes = SIZES[2:4] if quick else SIZES
    for dtype in ["f4", "f2", "f1"]:
        for size in sizes:
            for ws, wt in wraps_all:
                soa_wrap = ws in ("clamp_border", "mirror") or wt in ("clamp_border", "mirror")
                for mn, mg, op in filters:
                    # f1 takes the SoA path only with a border/mirror wrap, or textureLod with
                    # min != mag; everything else is the AoS path (notes/checks/sampling_aos.py)
                    if dtype == "f1" and not (soa_wrap or (op == "txl" and mn != mg)):
                        continue
                    if quick and rng.random() < 0.6:
                        continue
                    comps = int(rng.integers(1, 5))
                    border = BORDERS[int(rng.integers(0, 3))]
                    n, bad = run_sample_cfg(dtype, comps, size, ws, wt, mn, mg, op, border, rng, cache)
                    key = (f"{dtype} " + ("min!=mag " + op if mn != mg else f"{mn} {op}"),
                           "border/mirror" if soa_wrap else "repeat/edge")
                    r = rows.setdefault(key, [0, 0, 0])
                    r[0] += 1; r[1] += n; r[2] += bad
    return rows


def suite_rho(rng, quick, cache):
    """texture() with min != mag on a texture without mipmaps: the per-quad rho decision."""
    rows = {}
    for dtype in ["f4", "f2", "f1"]:
        for size in (SIZES[2:4] if quick else SIZES):
            for mn, mg in [("linear", "nearest"), ("nearest", "linear")]:
                ws = wt = "clamp_border" if dtype == "f1" else ["repeat", "clamp_edge"][int(rng.integers(0, 2))]
                n, bad = run_sample_cfg(dtype, int(rng.integers(1, 5)), size, ws, wt, mn, mg, "tex",
                                        BORDERS[0], rng, cache, uv_mode="rho")
                r = rows.setdefault((f"{dtype} min!=mag tex, quad-smooth coords", "rho near 1"), [0, 0, 0])
                r[0] += 1; r[1] += n; r[2] += bad
    return rows


def suite_integer(rng, quick, cache):
    rows = {}
    sizes = SIZES[2:4] if quick else SIZES
    for dtype in ["u1", "u2", "u4", "i1", "i2", "i4"]:
        for size in sizes:
            for ws, wt in [("repeat", "repeat"), ("clamp_edge", "clamp_edge"),
                           ("clamp_border", "clamp_border"), ("repeat", "clamp_border"), ("mirror", "mirror")]:
                for mn, mg in [("nearest", "nearest"), ("linear", "linear")]:
                    if mn == "linear" and size not in [(3, 5), (2, 2)]:
                        continue
                    comps = int(rng.integers(1, 5))
                    border = BORDERS[int(rng.integers(0, 5))]
                    n, bad = run_sample_cfg(dtype, comps, size, ws, wt, mn, mg, "tex", border, rng, cache)
                    key = (f"{dtype} " + ("NEAREST" if mn == "nearest" else "LINEAR=incomplete"),
                           "all wraps")
                    r = rows.setdefault(key, [0, 0, 0])
                    r[0] += 1; r[1] += n; r[2] += bad
    return rows


def suite_fetch_size(rng, quick):
    """texelFetch (random ivec2 in [-n-3, 2n+3] plus INT_MIN/INT_MAX, lod -2..levels+1 plus
    INT_MIN/INT_MAX) and textureSize (per-pixel random lod) on textures with and without mipmaps.
    Integer textures have no mipmaps through moderngl (glGenerateMipmap: GL_INVALID_OPERATION)."""
    import moderngl
    c = context()
    rows = {}
    vec = vector_ids(RW, RH)
    yy, xx = np.mgrid[0:RH, 0:RW]
    e0 = ((yy % 2 == 0) & (xx % 4 == 0)).ravel()
    first = np.zeros(vec.max() + 1, np.int64)
    first[vec[e0]] = np.nonzero(e0)[0]
    sizes = SIZES[2:4] if quick else SIZES
    for dtype in ["f1", "f2", "f4", "u1", "u2", "u4", "i1", "i2", "i4"]:
        for size in sizes:
            for mip in ([False, True] if dtype[0] == "f" else [False]):
                tw, th = size
                comps = int(rng.integers(1, 5))
                raw = texture_data(dtype, comps, tw, th, rng)
                tex = c.texture((tw, th), comps, raw.tobytes(), dtype=dtype)
                nl = 1
                if mip:
                    tex.build_mipmaps()
                    nl = 1 + int(np.floor(np.log2(max(tw, th))))
                levels = []
                for k in range(nl):
                    lw, lh = max(1, tw >> k), max(1, th >> k)
                    d = np.frombuffer(tex.read(level=k, alignment=1), NPDT[dtype]).reshape(lh, lw, comps)
                    kind, bits, dec = decode(d, dtype, comps)
                    levels.append(dec)
                T = Tex(levels, kind, bits, comps)
                x = rng.integers(-tw - 3, 2 * tw + 4, NPIX)
                y = rng.integers(-th - 3, 2 * th + 4, NPIX)
                sp = np.array([-2 ** 31, 2 ** 31 - 1, -1, 0], np.int64)
                for a in (x, y):
                    m = rng.random(NPIX) < 0.03
                    a[m] = sp[rng.integers(0, 4, m.sum())]
                lod = rng.integers(-2, nl + 2, NPIX)
                r = rng.random(NPIX)
                lod[r < 0.6] = 0
                lod[r > 0.97] = sp[rng.integers(0, 4, (r > 0.97).sum())]
                co = np.zeros((NPIX, 4), I32)
                co[:, 0], co[:, 1], co[:, 2] = x, y, lod
                got = render(dtype, "fetch", co.view(F32), tex)
                bad = mismatches(got, texel_fetch(T, x, y, lod), dtype[0] in "iu")
                key = (f"texelFetch {dtype}", "mipmaps" if mip else "no mipmaps")
                rr = rows.setdefault(key, [0, 0, 0]); rr[0] += 1; rr[1] += NPIX; rr[2] += bad
                slod = rng.integers(-2, nl + 2, NPIX)
                slod[rng.random(NPIX) < 0.02] = 2 ** 31 - 1
                co = np.zeros((NPIX, 4), I32)
                co[:, 0] = slod
                gs = render(dtype, "size", co.view(F32), tex)[:, :2]
                src = slod[first[vec]] if OPT["size_lod"] == "element0" else slod
                es = np.array([texture_size(T, int(v)) for v in src])
                key = ("textureSize " + ("float" if dtype[0] == "f" else "int"), "mipmaps" if mip else "no mipmaps")
                rr = rows.setdefault(key, [0, 0, 0]); rr[0] += 1; rr[1] += NPIX
                rr[2] += int((gs != es).any(axis=1).sum())
                # per-pixel lod hypothesis (ablation)
                ep = np.array([texture_size(T, int(v)) for v in slod])
                rr = rows.setdefault(("(ablation) textureSize per-pixel lod", ""), [0, 0, 0])
                rr[0] += 1; rr[1] += NPIX; rr[2] += int((gs != ep).any(axis=1).sum())
                tex.release()
    return rows


def suite_f1_noaos(rng, quick):
    """f1 with REPEAT / CLAMP_TO_EDGE normally takes the AoS path; with GALLIVM_PERF=
    no_aos_sampling (a separate process) it takes this SoA path: check the model there too."""
    env = dict(os.environ, GALLIVM_PERF="no_aos_sampling")
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--child-f1-noaos"] +
                         (["--quick"] if quick else []), env=env, capture_output=True, text=True)
    try:
        return {tuple(k.split("|")): v for k, v in json.loads(out.stdout.strip().splitlines()[-1]).items()}
    except Exception:
        print(out.stdout[-2000:], out.stderr[-2000:])
        return {}


def child_f1_noaos(quick):
    rng = np.random.default_rng(99)
    rows = {}
    for size in (SIZES[2:4] if quick else SIZES):
        for ws, wt in [("repeat", "repeat"), ("clamp_edge", "clamp_edge"), ("repeat", "clamp_edge")]:
            for mn, mg, op in [("nearest", "nearest", "tex"), ("linear", "linear", "tex"),
                               ("linear", "nearest", "tex")]:
                comps = int(rng.integers(1, 5))
                n, bad = run_sample_cfg("f1", comps, size, ws, wt, mn, mg, op, BORDERS[0], rng)
                key = f"f1 REPEAT/EDGE, GALLIVM_PERF=no_aos_sampling|{mn}/{mg} {op}"
                r = rows.setdefault(key, [0, 0, 0]); r[0] += 1; r[1] += n; r[2] += bad
    print(json.dumps(rows))


ABLATIONS = [
    ("lerp not fused: v0 + round(w*(v1-v0))", dict(fused=False)),
    ("no DAZ/FTZ", dict(daz=False)),
    ("bilinear y first, then x", dict(xy_order=False)),
    ("min!=mag: mag pixels use true NEAREST", dict(emulated_nearest=False)),
    ("min!=mag: vectors = 8 pixels of one row", dict(vector="row8")),
    ("texture() rho: quad TL on odd row", dict(rho_tl_even_row=False)),
    ("lod/weight compares ordered (NaN -> false)", dict(lod_unordered=False)),
    ("unorm8 = correctly rounded u/255", dict(unorm="exact")),
]


def main():
    quick = "--quick" in sys.argv
    if "--child-f1-noaos" in sys.argv:
        child_f1_noaos(quick)
        return
    rng = np.random.default_rng(2024)
    cache = []
    rows = {}
    rows.update(suite_sampling(rng, quick, cache))
    rows.update(suite_rho(rng, quick, cache))
    rows.update(suite_integer(rng, quick, cache))
    rows.update(suite_f1_noaos(rng, quick))
    rows.update(suite_fetch_size(rng, quick))
    print(f"{'configuration':44s} {'wraps / filters / levels':24s} {'cfgs':>5s} {'pixels':>9s} {'mismatch':>9s}")
    tp = tb = 0
    for (a, b), (n, p, bad) in rows.items():
        print(f"{a:44s} {b:24s} {n:5d} {p:9d} {bad:9d}")
        if not a.startswith("(ablation)"):
            tp += p; tb += bad
    print(f"{'TOTAL':44s} {'':24s} {'':5s} {tp:9d} {tb:9d}")
    print("\nAblations (same renders, model changed; mismatching pixels out of", sum(len(e[4]) for e in cache), "):")
    saved = dict(OPT)
    for name, change in ABLATIONS:
        OPT.update(change)
        bad = sum(reeval(e) for e in cache)
        OPT.clear(); OPT.update(saved)
        print(f"  {name:48s} {bad:9d}")


if __name__ == "__main__":
    main()
