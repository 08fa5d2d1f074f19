"""Model of Mesa 22.3.6 llvmpipe's GL_POINTS (as moderngl draws them: vao.render(moderngl.POINTS),
ctx.point_size, ctx.enable(moderngl.PROGRAM_POINT_SIZE) with gl_PointSize), checked bit-exactly against
llvmpipe.

Standalone: numpy + moderngl only. Every case draws random points (sizes 0.1-70 and specials, centres on a
1/512 grid, random floats, perspective w, outside the clip volume, near/far, partly off screen) into three
RGBA32F targets receiving

    o0 = (gl_PointCoord.x, gl_PointCoord.y, gl_FragCoord.z, gl_FragCoord.w)
    o1 = (smooth varying, noperspective varying, flat varying, gl_FrontFacing ? 1 : -1)
    o2 = (gl_FragCoord.x, gl_FragCoord.y, float(gl_VertexID) (flat int), 1)

and a Z24 depth renderbuffer (depth test LESS unless said otherwise), and compares every pixel with the model
below. Then the ablations: plausible wrong rules, same data.

    python points.py            # full run
    python points.py --quick    # fewer points / configurations
    python points.py --seed 5   # another random campaign (default seed 2027)

Sources (mesa-22.3.6-1+deb12u1): src/gallium/drivers/llvmpipe/lp_setup_point.c (try_setup_point,
texcoord_coef, point_persp_coeff, setup_point_fragcoord_coef), lp_bld_interp.c (attribs_update_simple),
lp_setup.c (lp_setup_bind_rasterizer, vpwh, draw_regions), lp_state_derived.c (check_linear_rasterizer),
src/gallium/auxiliary/draw/draw_pipe_clip.c (clip_point, clip_point_guard_xy), draw_context.c
(draw_update_clip_flags), draw_pipe_validate.c, draw_pipe_wide_point.c, draw_llvm.c (generate_viewport),
src/mesa/state_tracker/st_atom_rasterizer.c, src/mesa/main/points.c, src/util/u_math.h (util_iround).
See notes/llvmpipe-points.md.
"""
from __future__ import annotations

import sys
import time
import warnings

import numpy as np
import moderngl

F32 = np.float32
F64 = np.float64
QUICK = "--quick" in sys.argv
VALUES_ONLY = "--values-only" in sys.argv
warnings.simplefilter("ignore", RuntimeWarning)
W, H = (64, 48) if QUICK else (96, 72)
BACKGROUND = F32(-7.0)
INT_MIN = -(1 << 31)
LP_MAX_POINT_WIDTH = F32(255.0)          # lp_limits.h:97


def f32(x):
    return F32(x)


def fma(a, b, c):
    """float32 fused multiply-add through float64 (the product of two float32 is exact in float64)."""
    return (np.asarray(a, F64) * np.asarray(b, F64) + np.asarray(c, F64)).astype(F32)


def wrap32(v):
    """C int arithmetic as the x86-64 build does it (two's complement wrap)."""
    return ((int(v) + (1 << 31)) & 0xFFFFFFFF) - (1 << 31)


def cvtt(f):
    """(int) of a float32 on x86-64 (cvttss2si): truncation; NaN and out-of-range give INT_MIN."""
    if not np.isfinite(f) or f >= 2.0 ** 31 or f < -(2.0 ** 31):
        return INT_MIN
    return int(np.trunc(F64(f)))


def util_iround(f, rule=()):
    """src/util/u_math.h:158-177, the non-x86-32 branch: (int)(f + 0.5f) or (int)(f - 0.5f), in float32.
    So half away from zero, except where f +- 0.5f rounds in float32."""
    f = F32(f)
    if "snap_half_even" in rule:
        return cvtt(F32(np.rint(f)))
    if f >= 0:
        return cvtt(F32(f + F32(0.5)))
    return cvtt(F32(f - F32(0.5)))


def subpixel_snap(a, rule=()):
    return util_iround(F32(F32(256) * F32(a)), rule)   # lp_setup_point.c:300-304, FIXED_ONE * a in float


# --------------------------------------------------------------------------
# state as llvmpipe sees it
# --------------------------------------------------------------------------
class State:
    """The moderngl settings of one draw, translated as Mesa does."""

    def __init__(self, point_size=1.0, program_point_size=False, writes_psize=True, clamp_range=None,
                 offset=(0.0, 0.0), viewport=None, depth_test=True, rule=(), before=None):
        self.gl_point_size = F32(point_size)        # glPointSize stores the float (size <= 0 is an error)
        self.pps = bool(program_point_size)
        self.writes_psize = bool(writes_psize)
        self.offset = offset
        self.viewport = viewport if viewport is not None else (0, 0, W, H)
        self.depth_test = depth_test
        self.before = before                        # None, "clear" (fbo.clear) or "finish" (ctx.finish) first
        self.rule = set(rule)
        vx, vy, vw, vh = self.viewport
        # _mesa_get_viewport_xform (main/viewport.c): half_width = 0.5f * width, translate = half_width + x
        self.sx, self.sy = F32(F32(0.5) * F32(vw)), F32(F32(0.5) * F32(vh))
        self.tx, self.ty = F32(self.sx + F32(vx)), F32(self.sy + F32(vy))
        n, f = (0.0, 1.0) if clamp_range is None else clamp_range
        n, f = F32(min(max(n, 0.0), 1.0)), F32(min(max(f, 0.0), 1.0))
        self.clamp_range = clamp_range
        self.clamp = clamp_range is not None
        self.sz = F32(0.5 * (F64(f) - F64(n)))
        self.tz = F32(0.5 * (F64(n) + F64(f)))
        a, b = F32(self.tz - self.sz), F32(self.tz + self.sz)
        self.zmin, self.zmax = (a, b) if a < b else (b, a)
        # st_atom_rasterizer.c:229-235: without per-vertex size the size is clamped to
        # [Point.MinSize, Point.MaxSize] = [0, 255] (points.c:216-218); CLAMP keeps NaN.
        ps = self.gl_point_size
        if not self.pps:
            ps = F32(0) if ps < 0 else (F32(255) if ps > 255 else ps)
        self.raster_point_size = ps
        # draw_pipe_validate.c:167 -- wide_point_threshold = 10000 (lp_context.c:320)
        self.wide_point_stage = bool(self.raster_point_size > 10000.0)


# --------------------------------------------------------------------------
# vertex stage: outcodes and the window transform of the draw JIT (draw_llvm.c)
# --------------------------------------------------------------------------
def outcode(p, st):
    x, y, z, w = [F32(c) for c in p]
    m = (not x <= w) | (not F32(x + w) >= 0) << 1 | (not y <= w) << 2 | (not F32(y + w) >= 0) << 3
    if not st.clamp:                                        # draw_update_clip_flags: clip_z off with clamp
        m |= (not F32(z + w) >= 0) << 4 | (not z <= w) << 5
    return int(m)


def window_jit(p, st):
    x, y, z, w = [F32(c) for c in p]
    oow = F32(F32(1) / w)                                   # generate_viewport l.1456
    return (fma(F32(x * oow), st.sx, st.tx), fma(F32(y * oow), st.sy, st.ty),
            fma(F32(z * oow), st.sz, st.tz), oow)


def point_survives_clip(p, st):
    """draw_pipe_clip.c:647-652 clip_point: any outcode bit culls the point (its centre). The guard-band
    variant clip_point_guard_xy (l.661-685) is chosen only when draw->guard_band_points_xy, i.e.
    guard_band_xy (linear BGRA8 path only) or bypass_clip_points && draw->rasterizer->point_tri_clip
    (draw_context.c:285-288); st_atom_rasterizer.c:224 sets point_tri_clip only for GLES2, so never here.
    (llvmpipe's *setup* copy of point_tri_clip is point_size_per_vertex instead: see coverage().)"""
    m = outcode(p, st)
    if m == 0:
        return True
    if "guard_band_xy" not in st.rule:
        return False
    if m & ~0xF:
        return False                                        # clip_point_guard_xy: z / user planes cull
    x, y, _, w = [F32(c) for c in p]
    return bool(w > 0 and np.isfinite(x) and np.isfinite(y))


# --------------------------------------------------------------------------
# point setup (lp_setup_point.c try_setup_point) and the fragment stage
# --------------------------------------------------------------------------
def point_size(vertex_size, st):
    per_vertex = st.pps and "ignore_vertex_size" not in st.rule or "vertex_size_always" in st.rule
    size = vertex_size if (per_vertex and st.writes_psize) else st.raster_point_size
    size = F32(size)
    if size > LP_MAX_POINT_WIDTH:                            # l.337-338 (NaN stays NaN)
        size = LP_MAX_POINT_WIDTH
    return size


def vp_scissor(st):
    """lp_setup.c:890-897 vpwh, inclusive, applied to the draw region when point_tri_clip (l.1391-1409)."""
    vx, vy, vw, vh = st.viewport
    x0 = F32(st.tx - st.sx)
    y0 = F32(st.ty - abs(st.sy))
    return (cvtt(F32(x0 + F32(0.499))), cvtt(F32(F32(F32(st.sx * F32(2)) + x0) - F32(0.501))),
            cvtt(F32(y0 + F32(0.499))), cvtt(F32(F32(F32(abs(st.sy) * F32(2)) + y0) - F32(0.501))))


def setup_point(win, size, st):
    """Returns (X0, X1, Y0, Y1, fixed_width): pixel (px, py) is covered iff X0 <= 256*px < X1 and
    Y0 <= 256*py < Y1 (the four planes of l.512-539 with the fill-rule +1 on the left and top planes)."""
    rule = st.rule
    if "width_floor" in rule:
        fw = max(256, cvtt(F32(np.floor(F32(256) * size))))
    elif "width_round_int_pixels" in rule:
        fw = max(256, 256 * util_iround(size))
    else:
        fw = max(256, subpixel_snap(size, rule))           # l.377
    x, y = win[0], win[1]
    if "snap_no_offset" in rule:
        x0 = wrap32(subpixel_snap(x, rule) - 128 - fw // 2)
        y0 = wrap32(subpixel_snap(y, rule) - 128 - fw // 2)
    else:
        x0 = wrap32(subpixel_snap(F32(x - F32(0.5)), rule) - fw // 2)  # l.379-380 (fw > 0: / is floor)
        y0 = wrap32(subpixel_snap(F32(y - F32(0.5)), rule) - fw // 2)
    if "centre_symmetric" in rule:                          # x0 = snap(x - 0.5 - size/2) style
        x0 = wrap32(subpixel_snap(F32(x - F32(0.5)), rule) - (fw + 1) // 2)
        y0 = wrap32(subpixel_snap(F32(y - F32(0.5)), rule) - (fw + 1) // 2)
    x1, y1 = wrap32(x0 + fw), wrap32(y0 + fw)
    return x0, x1, y0, y1, fw


def coverage(x0, x1, y0, y1, st):
    px = np.arange(W)
    py = np.arange(H)
    if "fill_rule_closed" in st.rule:
        cx = (256 * px >= x0) & (256 * px <= x1)
        cy = (256 * py >= y0) & (256 * py <= y1)
    elif "fill_rule_bottom_left" in st.rule:
        cx = (256 * px >= x0) & (256 * px < x1)
        cy = (256 * py > y0) & (256 * py <= y1)
    else:
        cx = (256 * px >= x0) & (256 * px < x1)
        cy = (256 * py >= y0) & (256 * py < y1)
    if st.regions_vp is not None:
        vx0, vx1, vy0, vy1 = st.regions_vp
        cx &= (px >= vx0) & (px <= vx1)
        cy &= (py >= vy0) & (py <= vy1)
    return cy[:, None] & cx[None, :]


def pointcoord(win, fw, st):
    """texcoord_coef (l.107-162) in C: dadx = 256.0f / (float)fixed_width, a0 = 0.5 - (dadx*x0 + dady*y0)
    with the 0.5 a double literal; PIPE_SPRITE_COORD_LOWER_LEFT for a user FBO (st_atom_rasterizer.c:204-208:
    GL_UPPER_LEFT ^ Y_0_BOTTOM) negates dady. gl_PointCoord is LP_INTERP_PERSPECTIVE (nir_to_tgsi_info.c:547-561,
    INTERP_MODE_NONE -> PERSPECTIVE), so the planes are multiplied by w0 = 1/w in setup and the pixel value by
    1/w0 in the shader."""
    rule = st.rule
    x0 = F32(win[0] - F32(0.5))
    y0 = F32(win[1] - F32(0.5))
    w0 = win[3]
    if "pcoord_size_from_float" in rule:
        dadx = F32(F32(1) / F32(max(F32(1), st.cur_size)) if np.isfinite(st.cur_size) else F32(1))
    else:
        dadx = F32(F32(256) / F32(fw))
    dady_t = dadx if "pcoord_upper_left" in rule else F32(-dadx)
    zero = F32(0)
    a0s = F32(0.5 - F64(F32(F32(dadx * x0) + F32(zero * y0))))
    a0t = F32(0.5 - F64(F32(F32(zero * x0) + F32(dady_t * y0))))
    if "pcoord_a0_float" in rule:
        a0s = F32(F32(0.5) - F32(F32(dadx * x0) + F32(zero * y0)))
        a0t = F32(F32(0.5) - F32(F32(zero * x0) + F32(dady_t * y0)))
    dxs, dys, dxt, dyt = dadx, zero, zero, dady_t
    persp = "pcoord_linear" not in rule
    if persp:
        dxs, dys, a0s = F32(dxs * w0), F32(dys * w0), F32(a0s * w0)
        dxt, dyt, a0t = F32(dxt * w0), F32(dyt * w0), F32(a0t * w0)
    px = np.arange(W, dtype=F32)[None, :]
    py = np.arange(H, dtype=F32)[:, None]
    if "pcoord_no_fma" in rule:
        s = (F32(a0s) + (dxs * px).astype(F32) + (dys * py).astype(F32)).astype(F32)
        t = (F32(a0t) + (dxt * px).astype(F32) + (dyt * py).astype(F32)).astype(F32)
    else:
        s = fma(dys, py, fma(dxs, px, a0s))
        t = fma(dyt, py, fma(dxt, px, a0t))
    s, t = np.broadcast_to(s, (H, W)), np.broadcast_to(t, (H, W))
    if persp:
        oow = F32(F32(1) / w0)                                   # lp_build_rcp: a true division
        if "persp_divide" in rule:
            s, t = (s / w0).astype(F32), (t / w0).astype(F32)
        else:
            s, t = (s * oow).astype(F32), (t * oow).astype(F32)
    return s, t


def varyings(vals, w0, st):
    """smooth: point_persp_coeff (l.76-96) a0 = v * w0 (C float), the shader's fma(0, x, a0) then * (1/w0);
    noperspective: LP_INTERP_LINEAR with constant_coef, fma(0, x, v) (so -0.0 -> +0.0); flat: a0 as is."""
    vs, vn, vf = [F32(v) for v in vals]
    if "smooth_exact" in st.rule:
        smooth = vs
    elif "smooth_divide" in st.rule:
        smooth = F32(F32(F32(F32(vs * w0) + F32(0)) + F32(0)) / w0)
    else:
        smooth = F32(F32(F32(F32(vs * w0) + F32(0)) + F32(0)) * F32(F32(1) / w0))
    nop = vn if "nop_exact" in st.rule else F32(F32(vn + F32(0)) + F32(0))
    return smooth, nop, vf


def wide_point_coverage(win, vertex_size, st):
    """draw_pipe_wide_point.c:124-194, used when draw's rasterizer point_size > wide_point_threshold = 10000
    (draw_pipe_validate.c:167; only reachable with PROGRAM_POINT_SIZE, since otherwise st clamps the size to
    255): the point becomes two triangles (v0, v2, v3), (v0, v3, v1) in window coordinates, half_size = the
    vertex's gl_PointSize * 0.5f when PROGRAM_POINT_SIZE and written, else 0.5f * ctx.point_size; xbias =
    0.125, ybias = -0.125 (half_pixel_center). No 255 clamp. They are rasterized as triangles (lp_setup_tri.c:
    snap round-half-even of (x - 0.5) * 256, top-left fill rule), within the same draw regions."""
    if st.pps and st.writes_psize:
        half = F32(F32(vertex_size) * F32(0.5))
    else:
        half = F32(F32(0.5) * st.raster_point_size)
    xb, yb = F32(0.125), F32(-0.125)
    left, right = F32(-half + xb), F32(half + xb)
    bot, top = F32(half + yb), F32(-half + yb)
    x, y = win[0], win[1]
    v = [(F32(x + left), F32(y + top)), (F32(x + left), F32(y + bot)),
         (F32(x + right), F32(y + top)), (F32(x + right), F32(y + bot))]
    cov = np.zeros((H, W), bool)
    for tri in ((0, 2, 3), (0, 3, 1)):
        P3 = [v[i] for i in tri]
        X = [np.rint(F32(F32(p[0] - F32(0.5)) * F32(256))) for p in P3]
        Y = [np.rint(F32(F32(p[1] - F32(0.5)) * F32(256))) for p in P3]
        if not all(np.isfinite(X + Y)) or max(abs(F64(a)) for a in X + Y) > 2.0 ** 30:
            continue
        X = [int(a) for a in X]; Y = [int(a) for a in Y]
        area = (X[0] - X[1]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[0] - Y[1])
        if area == 0:
            continue
        if area < 0:
            X = [X[1], X[0], X[2]]; Y = [Y[1], Y[0], Y[2]]
        py, px = np.mgrid[0:H, 0:W].astype(np.int64)
        inside = np.ones((H, W), bool)
        for i in range(3):
            j = (i + 1) % 3
            dcdx, dcdy = Y[i] - Y[j], X[i] - X[j]
            c = dcdx * X[i] - dcdy * Y[i] + (1 if dcdx < 0 or (dcdx == 0 and dcdy > 0) else 0)
            inside &= (c - dcdx * 256 * px + dcdy * 256 * py) > 0
        cov |= inside
    if st.regions_vp is not None:
        vx0, vx1, vy0, vy1 = st.regions_vp
        cov[:, :max(vx0, 0)] = False; cov[:, vx1 + 1:] = False
        cov[:max(vy0, 0), :] = False; cov[vy1 + 1:, :] = False
    return cov


def model_run(draws, rule=()):
    """draws: list of (pos (N,4), size (N,), vals (N,3), State). Returns o0, o1, o2 (H, W, 4) and z24."""
    o0 = np.full((H, W, 4), BACKGROUND, F32)
    o1 = np.full((H, W, 4), BACKGROUND, F32)
    o2 = np.full((H, W, 4), BACKGROUND, F32)
    zbuf = np.full((H, W), 0xFFFFFF, np.int64)
    px = np.arange(W, dtype=F32)
    py = np.arange(H, dtype=F32)
    regions_vp, last_vp = None, None
    for k, (pos, sizes, vals, st) in enumerate(draws):
        if rule:
            st = State(st.gl_point_size, st.pps, st.writes_psize, st.clamp_range, st.offset, st.viewport,
                       st.depth_test, set(rule) | st.rule, st.before)
        if st.before == "clear":                                # fbo.clear: no new scene
            for o in (o0, o1, o2):
                o[...] = BACKGROUND
            zbuf[...] = 0xFFFFFF
        # lp_setup.c:1372-1411: draw_regions (the framebuffer, intersected with the viewport rectangle vpwh
        # when setup->point_tri_clip = PROGRAM_POINT_SIZE) are recomputed only when LP_SETUP_NEW_SCISSOR is
        # dirty: the first draw of a scene (lp_setup_reset sets dirty = ~0; every run() starts after a
        # readback) or after the framebuffer, viewport or scissor changed (l.415, 807, 898). Toggling
        # PROGRAM_POINT_SIZE alone does not dirty it, so the scissor follows the state of that draw.
        if k == 0 or st.viewport != last_vp or st.before == "finish" or "vp_scissor_not_stale" in st.rule:
            # the wide-point stage binds its own no-cull rasterizer state (draw_context.c:1039-1060, memset
            # to 0, so point_size_per_vertex = 0) before the first vertex reaches setup: no viewport scissor
            tri_clip = st.pps and not (st.wide_point_stage and "no_wide_point_stage" not in st.rule
                                       and "wide_keeps_tri_clip" not in st.rule)
            regions_vp = vp_scissor(st) if (tri_clip or "vp_scissor_always" in st.rule) else None
        last_vp = st.viewport
        st.regions_vp = None if "no_vp_scissor" in st.rule else regions_vp
        for i in range(len(pos)):
            if not point_survives_clip(pos[i], st):
                continue
            win = window_jit(pos[i], st)
            if st.wide_point_stage and "no_wide_point_stage" not in st.rule:
                cov = wide_point_coverage(win, sizes[i], st)
                # measured: gl_PointCoord reads (0, 0) and gl_FrontFacing false on these triangles (the
                # stage's extra PCOORD attribute does not reach llvmpipe's fragment input; the no-cull
                # rasterizer state it binds makes the quad back-facing); z, w and varyings are the vertex's
                s = t = np.zeros((H, W), F32)
                facing = F32(-1)
            else:
                size = point_size(sizes[i], st)
                x0, x1, y0, y1, fw = setup_point(win, size, st)
                st.cur_size = size
                cov = coverage(x0, x1, y0, y1, st)
                if cov.any():
                    s, t = pointcoord(win, fw, st)
                facing = F32(1)
            if not cov.any():
                continue
            z = F32(win[2] + F32(0))                            # fma(0, x, z), fma(0, y, .), + a0[0][0] = 0
            if "offset_applies" in st.rule and st.offset != (0.0, 0.0):
                z = F32(z + F32(F64(st.offset[1]) * (2.0 / 0xFFFFFF)))
            zc = F32(min(max(z, F32(0)), F32(1))) if not np.isnan(z) else F32(1)
            if st.clamp:
                zc = F32(min(max(zc, st.zmin), st.zmax))
            z24 = int(np.rint(F32(zc * F32(16777215))))
            smooth, nop, flat = varyings(vals[i], win[3], st)
            if st.depth_test:
                cov = cov & (z24 < zbuf)
            zbuf[cov] = z24 if st.depth_test else zbuf[cov]
            o0[cov] = np.stack([s[cov], t[cov], np.full(cov.sum(), z, F32), np.full(cov.sum(), win[3], F32)], 1)
            o1[cov] = (smooth, nop, flat, facing)
            yy, xx = np.nonzero(cov)
            o2[cov] = np.stack([px[xx] + F32(0.5), py[yy] + F32(0.5), np.full(len(xx), F32(i)),
                                np.ones(len(xx), F32)], 1)
    return o0, o1, o2, zbuf


# --------------------------------------------------------------------------
# llvmpipe
# --------------------------------------------------------------------------
VS = """#version 330
in vec4 in_pos; in float in_size; in vec3 in_v;
out float v_s; noperspective out float v_n; flat out float v_f; flat out int v_id;
void main() { gl_Position = in_pos; %s v_s = in_v.x; v_n = in_v.y; v_f = in_v.z; v_id = gl_VertexID; }"""
FS = """#version 330
in float v_s; noperspective in float v_n; flat in float v_f; flat in int v_id;
layout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1; layout(location = 2) out vec4 o2;
void main() {
    o0 = vec4(gl_PointCoord, gl_FragCoord.z, gl_FragCoord.w);
    o1 = vec4(v_s, v_n, v_f, gl_FrontFacing ? 1.0 : -1.0);
    o2 = vec4(gl_FragCoord.xy, float(v_id), 1.0);
}"""


class GL:
    def __init__(self):
        self.ctx = ctx = moderngl.create_standalone_context(backend="egl", require=330)
        self.prog = {True: ctx.program(vertex_shader=VS % "gl_PointSize = in_size;", fragment_shader=FS),
                     False: ctx.program(vertex_shader=VS % "", fragment_shader=FS)}
        self.tex = [ctx.texture((W, H), 4, dtype="f4") for _ in range(3)]
        self.rb = ctx.depth_renderbuffer((W, H))
        self.fbo = ctx.framebuffer(self.tex, self.rb)

    def run(self, draws):
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, W, H)
        self.fbo.clear(BACKGROUND, BACKGROUND, BACKGROUND, BACKGROUND, depth=1.0)
        for pos, sizes, vals, st in draws:
            if st.before == "clear":
                self.fbo.clear(BACKGROUND, BACKGROUND, BACKGROUND, BACKGROUND, depth=1.0)
            elif st.before == "finish":
                ctx.finish()
            ctx.point_size = float(st.gl_point_size)
            flags = moderngl.PROGRAM_POINT_SIZE if st.pps else 0
            if st.depth_test:
                flags |= moderngl.DEPTH_TEST
            ctx.enable_only(flags)
            ctx.depth_func = "<"
            ctx.depth_clamp_range = st.clamp_range
            ctx.polygon_offset = st.offset
            ctx.viewport = st.viewport
            prog = self.prog[st.writes_psize]
            data = np.zeros(len(pos), [("p", "f4", 4), ("s", "f4"), ("v", "f4", 3)])
            data["p"], data["s"], data["v"] = pos, sizes, vals
            names = ["in_pos", "in_size", "in_v"] if st.writes_psize else ["in_pos", "in_v"]
            fmt = "4f 1f 3f" if st.writes_psize else "4f 4x 3f"
            vao = ctx.vertex_array(prog, [(ctx.buffer(data.tobytes()), fmt, *names)])
            vao.render(moderngl.POINTS)
            vao.release()
        ctx.polygon_offset = (0.0, 0.0)
        ctx.depth_clamp_range = None
        ctx.viewport = (0, 0, W, H)
        ctx.enable_only(0)
        outs = [np.frombuffer(self.fbo.read(components=4, dtype="f4", attachment=k), F32).reshape(H, W, 4)
                for k in range(3)]
        dep = np.frombuffer(self.fbo.read(attachment=-1, components=1, dtype="f4"), F32).reshape(H, W)
        return outs + [dep]


def z24_to_read_float(z24):
    """What fbo.read(attachment=-1, dtype='f4') returns for a Z24 value (u_format_zs.c, in double)."""
    return (z24.astype(F64) * (1.0 / 0xFFFFFF)).astype(F32)


def same(a, b):
    """Bitwise equality (so -0.0 != +0.0), any NaN equal to any NaN, unless --values-only."""
    if VALUES_ONLY:
        return (a == b) | (np.isnan(a) & np.isnan(b))
    a, b = np.ascontiguousarray(a, F32), np.ascontiguousarray(b, F32)
    return (a.view(np.uint32) == b.view(np.uint32)) | (np.isnan(a) & np.isnan(b))


KEYS = ["pixels", "coverage", "id", "pcoord", "fragz", "fragw", "fragxy", "smooth", "noperspective", "flat",
        "facing", "z24"]


def compare(ref, mod):
    r0, r1, r2, dep = ref
    m0, m1, m2, zbuf = mod
    cov_r, cov_m = r2[..., 3] != BACKGROUND, m2[..., 3] != BACKGROUND
    both = cov_r & cov_m

    def bad(a, b):
        return int((both & ~np.all(same(a, b), -1) if a.ndim == 3 else both & ~same(a, b)).sum())
    return {"pixels": int((cov_r | cov_m).sum()),
            "coverage": int((cov_r != cov_m).sum()),
            "id": bad(r2[..., 2], m2[..., 2]),
            "pcoord": bad(r0[..., :2], m0[..., :2]),
            "fragz": bad(r0[..., 2], m0[..., 2]),
            "fragw": bad(r0[..., 3], m0[..., 3]),
            "fragxy": bad(r2[..., :2], m2[..., :2]),
            "smooth": bad(r1[..., 0], m1[..., 0]),
            "noperspective": bad(r1[..., 1], m1[..., 1]),
            "flat": bad(r1[..., 2], m1[..., 2]),
            "facing": bad(r1[..., 3], m1[..., 3]),
            "z24": int((~same(dep, z24_to_read_float(zbuf))).sum())}


# --------------------------------------------------------------------------
# point generators (clip positions)
# --------------------------------------------------------------------------
VP_EXACT = (-16, -24, 128, 128)      # scale 64: window = fma(ndc, 64, translate) is exact for ndc on a grid


def clip_from_window(xw, yw, z, w, vp):
    st = State(viewport=vp)
    ndc_x = (np.asarray(xw, F64) - F64(st.tx)) / F64(st.sx)
    ndc_y = (np.asarray(yw, F64) - F64(st.ty)) / F64(st.sy)
    w = np.asarray(w, F64)
    return np.stack([ndc_x * w, ndc_y * w, np.asarray(z, F64) * w, w], 1).astype(F32)


def gen_points(r, n, kind):
    """Returns (pos (n, 4) float32 clip, viewport)."""
    z = r.uniform(-0.95, 0.95, n)
    if kind == "grid":            # centres on a 1/512 grid: every snap 256*(x - 0.5) is an integer or a tie
        xw = np.round(r.uniform(-3, W + 3, n) * 512) / 512
        yw = np.round(r.uniform(-3, H + 3, n) * 512) / 512
        k = r.random(n) < 0.3                                  # some exact pixel centres and edges
        xw[k] = np.floor(xw[k]) + r.choice([0.0, 0.5, 0.5 + 1 / 512, 0.5 - 1 / 512, 1 / 512], k.sum())
        return clip_from_window(xw, yw, z, np.ones(n), VP_EXACT), VP_EXACT
    if kind == "float":
        ndc = r.uniform(-1, 1, (n, 2))
        return np.concatenate([ndc, z[:, None], np.ones((n, 1))], 1).astype(F32), (0, 0, W, H)
    if kind == "perspective":
        w = r.uniform(0.25, 4.0, n)
        ndc = r.uniform(-1, 1, (n, 2))
        return (np.concatenate([ndc, z[:, None], np.ones((n, 1))], 1) * w[:, None]).astype(F32), (0, 0, W, H)
    if kind == "clip":            # centres outside x/y and near/far, negative w
        w = r.uniform(0.5, 3.0, n) * np.where(r.random(n) < 0.1, -1, 1)
        ndc = np.concatenate([r.uniform(-1.3, 1.3, (n, 2)), r.uniform(-1.4, 1.4, (n, 1))], 1)
        return (np.concatenate([ndc, np.ones((n, 1))], 1) * np.abs(w)[:, None]
                * np.where(w < 0, -1, 1)[:, None] ** np.array([0, 0, 0, 1])).astype(F32), (0, 0, W, H)
    if kind == "special":
        sp = np.array([[0, 0, 0, 0], [0.2, 0.1, 0.3, np.inf], [np.nan, 0, 0, 1], [0, 0, np.nan, 1],
                       [0, 0, 0, np.nan], [np.inf, 0, 0, 1], [0.5, -0.5, 0.0, -0.0], [-0.25, 0.25, 0, 1e-30],
                       [1, 1, 1, 1], [-1, -1, -1, 1], [1, -1, 0.999, 1], [0.3, 0.3, 1e-3, 1e30],
                       [0.1, -0.2, -1.0, 1.0], [-0.3, 0.2, 1.0, 1.0]], F64)
        return sp.astype(F32), (0, 0, W, H)
    raise ValueError(kind)


SPECIAL_SIZES = np.array([0, -1, -0.0, np.nan, np.inf, -np.inf, 0.5, 0.999, 1, 1.001, 1 + 1 / 512, 1.5, 2,
                          2 + 1 / 512, 2.3, 2.5 - 1 / 512, 3, 4, 5.5, 7.5, 63.7, 64, 70, 254.9, 255, 255.2,
                          300, 1e10, 9999, 10001, 1e-30], F32)


def gen_sizes(r, n, kind):
    if kind == "uniform":
        return r.uniform(0.1, 70, n).astype(F32)
    if kind == "grid":            # 256*size an integer or a tie
        return (np.round(r.uniform(0.5, 12, n) * 512) / 512).astype(F32)
    if kind == "special":
        return r.choice(SPECIAL_SIZES, n).astype(F32)
    if kind == "small":
        return r.uniform(0.1, 4.0, n).astype(F32)
    raise ValueError(kind)


def vals_for(r, n):
    v = r.uniform(-100, 100, (n, 3)).astype(F32)
    v[r.random((n, 3)) < 0.05] = F32(-0.0)
    return v


# --------------------------------------------------------------------------
# the cases
# --------------------------------------------------------------------------
def cases(r):
    n = 12 if QUICK else 30
    out = []

    def add(group, name, draws):
        out.append((group, name, draws))

    # 1. ctx.point_size (PROGRAM_POINT_SIZE off; the shader writes a different gl_PointSize, ignored)
    ctx_sizes = [1.0, 1.5, 2.0, 2.3, 3.0, 4.0, 63.7, 0.1, 7.5, 2 + 1 / 512, 5 - 1 / 512, 255.0, 1000.0]
    for kind in ("grid", "float"):
        draws = []
        for k, cs in enumerate(ctx_sizes if not QUICK else ctx_sizes[:6]):
            pos, vp = gen_points(r, n // 2, kind)
            draws.append((pos, gen_sizes(r, len(pos), "uniform"), vals_for(r, len(pos)), State(cs, False, viewport=vp)))
        add("ctx.point_size", f"{kind} centres, {len(draws)} sizes", draws)
    for cs in (float(r.uniform(0.1, 70)), float(r.uniform(0.1, 70)), np.nan, np.inf, 1e-3):
        pos, vp = gen_points(r, n, "grid")
        add("ctx.point_size", f"size {cs:.6g}", [(pos, gen_sizes(r, n, "uniform"), vals_for(r, n), State(cs, False, viewport=vp))])
    # 2. gl_PointSize with PROGRAM_POINT_SIZE
    for kind in ("grid", "float"):
        for sk in ("uniform", "grid", "special", "small"):
            pos, vp = gen_points(r, n, kind)
            add("gl_PointSize", f"{kind} centres, {sk} sizes",
                [(pos, gen_sizes(r, n, sk), vals_for(r, n), State(float(r.uniform(1, 9)), True, viewport=vp))])
    # 3. PROGRAM_POINT_SIZE on, gl_PointSize not written: ctx.point_size, unclamped below the draw stage
    for cs in (2.3, 17.25, 0.3, 1000.0, 9999.0):
        pos, vp = gen_points(r, n, "grid")
        add("PPS, no gl_PointSize", f"ctx size {cs}", [(pos, gen_sizes(r, n, "uniform"), vals_for(r, n),
                                                      State(cs, True, writes_psize=False, viewport=vp))])
    # 4. perspective w: varyings, gl_PointCoord, gl_FragCoord.w
    for pps in (False, True):
        for rep in range(1 if QUICK else 3):
            pos, vp = gen_points(r, n, "perspective")
            add("perspective", f"PPS={pps} #{rep}", [(pos, gen_sizes(r, n, "uniform"), vals_for(r, n),
                                                     State(float(r.uniform(1, 40)), pps, viewport=vp))])
    # 5. clipping: centres outside x/y, near/far, w < 0, with and without depth clamp
    for pps in (False, True):
        for cr in (None, (0.2, 0.8), (0.0, 1.0)):
            pos, vp = gen_points(r, n * 2, "clip")
            add("clipping", f"PPS={pps} depth_clamp_range={cr}", [(pos, gen_sizes(r, len(pos), "uniform"),
                                                                  vals_for(r, len(pos)),
                                                                  State(float(r.uniform(1, 40)), pps, clamp_range=cr))])
    # 6. special positions (w = 0, w = inf, NaN, on the clip planes)
    for pps in (False, True):
        pos, vp = gen_points(r, 0, "special")
        add("special positions", f"PPS={pps}", [(pos, gen_sizes(r, len(pos), "small") * 4, vals_for(r, len(pos)),
                                                 State(6.5, pps))])
    # 7. a viewport smaller than the framebuffer: centres culled at its edges, squares scissored to it
    #    only with PROGRAM_POINT_SIZE (setup->point_tri_clip), and that scissor is stale (see model_run)
    V1, V2 = (10, 7, 50, 30), (-20, 20, 90, 41)
    for pps in (False, True):
        for vp in (V1, V2):
            pos = np.concatenate([r.uniform(-1.2, 1.2, (n, 2)), r.uniform(-0.9, 0.9, (n, 1)), np.ones((n, 1))], 1).astype(F32)
            add("viewport", f"PPS={pps} viewport={vp}", [(pos, gen_sizes(r, n, "uniform") * 0.5, vals_for(r, n),
                                                         State(float(r.uniform(4, 20)), pps, viewport=vp))])
    seqs = [("PPS off then on, same viewport", (False, True), (V1, V1)),
            ("PPS on then off, same viewport", (True, False), (V1, V1)),
            ("PPS off then on, viewport changes", (False, True), (V1, V2)),
            ("PPS on then off, viewport changes", (True, False), (V2, V1)),
            ("PPS on, off, on, same viewport", (True, False, True), (V2, V2, V2)),
            ("PPS on, fbo.clear, off, same viewport", (True, False), (V1, V1), (None, "clear")),
            ("PPS off, fbo.clear, on, same viewport", (False, True), (V1, V1), (None, "clear")),
            ("PPS on, ctx.finish, off, same viewport", (True, False), (V1, V1), (None, "finish")),
            ("PPS off, ctx.finish, on, same viewport", (False, True), (V1, V1), (None, "finish"))]
    for name, ppss, vps, *bef in seqs:
        draws = []
        for j, (pps, vp) in enumerate(zip(ppss, vps)):
            pos = np.concatenate([r.uniform(-1, 1, (n, 2)), r.uniform(-0.9, 0.9, (n, 1)), np.ones((n, 1))], 1).astype(F32)
            draws.append((pos, gen_sizes(r, n, "uniform") * 0.4, vals_for(r, n),
                          State(float(r.uniform(4, 20)), pps, viewport=vp, before=bef[0][j] if bef else None)))
        add("viewport", name, draws)
    # 8. polygon offset (moderngl enables GL_POLYGON_OFFSET_POINT too): no effect on GL_POINTS
    for pps in (False, True):
        for off in ((1.0, 1.0), (0.0, 1e5), (-4.0, -3e4)):
            pos, vp = gen_points(r, n, "perspective")
            add("polygon offset", f"PPS={pps} offset={off}", [(pos, gen_sizes(r, n, "uniform"), vals_for(r, n),
                                                              State(9.0, pps, offset=off, viewport=vp))])
    # 9. depth test off (draw order), and several draws mixing both modes
    for pps in (False, True):
        pos, vp = gen_points(r, n, "grid")
        add("depth test off", f"PPS={pps}", [(pos, gen_sizes(r, n, "uniform"), vals_for(r, n),
                                               State(11.0, pps, viewport=vp, depth_test=False))])
    draws = []
    for k in range(6):
        kind = ["grid", "float", "perspective"][k % 3]
        pos, vp = gen_points(r, n // 2, kind)
        draws.append((pos, gen_sizes(r, len(pos), "uniform"), vals_for(r, len(pos)),
                      State(float(r.uniform(0.5, 30)), bool(k % 2), viewport=vp)))
    add("mixed", "6 draws, both modes", draws)
    # 9b. one draw of 5000 points (more than one draw-module segment of 4096 vertices), some clipped
    if not QUICK:
        m = 5000
        pos = np.concatenate([r.uniform(-1.05, 1.05, (m, 2)), r.uniform(-1, 1, (m, 1)), np.ones((m, 1))], 1).astype(F32)
        add("mixed", "5000 points in one draw, PPS", [(pos, gen_sizes(r, m, "small"), vals_for(r, m), State(1.0, True))])
    # 10. ctx.point_size > 10000 with PROGRAM_POINT_SIZE: the draw module's wide-point stage (triangles)
    for cs, wr, sk, kind, vp in ((20000.0, True, "uniform", "grid", None), (20000.0, True, "special", "float", None),
                                 (np.inf, True, "uniform", "perspective", None), (1e5, False, "uniform", "grid", None),
                                 (np.inf, False, "uniform", "grid", None), (20000.0, True, "uniform", "float", V1),
                                 (10000.5, True, "grid", "grid", None), (10000.0, True, "grid", "grid", None)):
        pos, vp0 = gen_points(r, n, kind)
        sizes = gen_sizes(r, n, sk)
        if sk == "uniform":
            sizes[:2] = (300.0, 0.3)
        add("wide-point stage", f"ctx size {cs}, gl_PointSize {'written' if wr else 'not written'}, {sk} sizes"
            + (f", viewport {vp}" if vp else ""),
            [(pos, sizes, vals_for(r, n), State(cs, True, writes_psize=wr, viewport=vp or vp0))])
    for name, css in (("PPS size 9 then wide, same viewport", (9.0, 20000.0)),
                      ("wide then PPS size 9, same viewport", (20000.0, 9.0))):
        draws = []
        for cs in css:
            pos = np.concatenate([r.uniform(-1, 1, (n, 2)), r.uniform(-0.9, 0.9, (n, 1)), np.ones((n, 1))], 1).astype(F32)
            draws.append((pos, gen_sizes(r, n, "uniform") * 0.4, vals_for(r, n), State(cs, True, viewport=V1)))
        add("wide-point stage", name, draws)
    return out


# --------------------------------------------------------------------------
# ablations: plausible wrong rules
# --------------------------------------------------------------------------
ABLATIONS = [
    ("snap: round half to even (as triangles) instead of util_iround's half away from zero", ("snap_half_even",)),
    ("snap: x0 = round(256*x) - 128 - w/2 (no float x - 0.5 first)", ("snap_no_offset",)),
    ("width: floor(256*size) instead of round", ("width_floor",)),
    ("width: whole pixels (round(size) * 256)", ("width_round_int_pixels",)),
    ("square: x0 = snap - ceil(w/2) (odd widths centred the other way)", ("centre_symmetric",)),
    ("fill rule: closed square [x0, x1]", ("fill_rule_closed",)),
    ("fill rule: bottom-left (y0, y1]", ("fill_rule_bottom_left",)),
    ("size: gl_PointSize used even without PROGRAM_POINT_SIZE", ("vertex_size_always",)),
    ("size: PROGRAM_POINT_SIZE ignored (ctx.point_size always)", ("ignore_vertex_size",)),
    ("clip: guard band for x/y (cull only on z, w <= 0, non-finite)", ("guard_band_xy",)),
    ("scissor: no viewport scissor", ("no_vp_scissor",)),
    ("scissor: viewport scissor also without PROGRAM_POINT_SIZE", ("vp_scissor_always",)),
    ("scissor: viewport scissor follows each draw's PROGRAM_POINT_SIZE (not stale)", ("vp_scissor_not_stale",)),
    ("gl_PointCoord: t origin lower-left in GL terms (PIPE UPPER_LEFT)", ("pcoord_upper_left",)),
    ("gl_PointCoord: linear (no * w0, / w0)", ("pcoord_linear",)),
    ("gl_PointCoord: divided by w0 instead of * (1/w0)", ("persp_divide",)),
    ("gl_PointCoord: a0 = 0.5f - ... in float32", ("pcoord_a0_float",)),
    ("gl_PointCoord: a0 + dadx*x + dady*y without FMA", ("pcoord_no_fma",)),
    ("gl_PointCoord: dadx = 1/max(1, size) from the float size", ("pcoord_size_from_float",)),
    ("smooth varying: exact vertex value", ("smooth_exact",)),
    ("smooth varying: (v*w0)/w0 (division)", ("smooth_divide",)),
    ("noperspective varying: the vertex value bit for bit (-0.0 kept)", ("nop_exact",)),
    ("wide points: no draw-module wide-point stage above 10000 (setup's 255 clamp instead)", ("no_wide_point_stage",)),
    ("wide points: viewport scissor as for PROGRAM_POINT_SIZE (state not replaced by the stage's)", ("wide_keeps_tri_clip",)),
    ("polygon offset applied to points (units * 2/(2^24-1))", ("offset_applies",)),
]


def main():
    t0 = time.time()
    seed = int(sys.argv[sys.argv.index("--seed") + 1]) if "--seed" in sys.argv else 2027
    r = np.random.default_rng(seed)
    gl = GL()
    allc = cases(r)
    print(f"llvmpipe: {gl.ctx.info['GL_RENDERER']}, {W}x{H}, {'quick' if QUICK else 'full'} run, seed {seed}")
    print(f"GL_POINT_SIZE_RANGE {gl.ctx.info['GL_POINT_SIZE_RANGE']}, "
          f"GL_POINT_SIZE_GRANULARITY {gl.ctx.info['GL_POINT_SIZE_GRANULARITY']}")
    print("| group | case | points | " + " | ".join(KEYS) + " |")
    print("|---" * (len(KEYS) + 3) + "|")
    totals, refs, bad = {}, [], 0
    for group, name, draws in allc:
        ref = gl.run(draws)
        refs.append(ref)
        res = compare(ref, model_run(draws))
        npts = sum(len(d[0]) for d in draws)
        tot = totals.setdefault(group, {k: 0 for k in ["cases", "points"] + KEYS})
        tot["cases"] += 1
        tot["points"] += npts
        for k in KEYS:
            tot[k] += res[k]
        bad += sum(res[k] for k in KEYS if k != "pixels")
        print(f"| {group} | {name} | {npts} | " + " | ".join(str(res[k]) for k in KEYS) + " |")
    print("\nTotals")
    print("| group | cases | points | " + " | ".join(KEYS) + " |")
    print("|---" * (len(KEYS) + 3) + "|")
    for g, tot in totals.items():
        print(f"| {g} | " + " | ".join(str(tot[k]) for k in ["cases", "points"] + KEYS) + " |")
    print("\nAblations (mismatching pixels over all cases; 'values' = pcoord+fragz+fragw+varyings+id)")
    print("| ablation | coverage | z24 | pcoord | smooth | noperspective | values | of pixels |")
    print("|---|---|---|---|---|---|---|---|")
    for label, rule in ABLATIONS:
        acc = {k: 0 for k in KEYS}
        for (group, name, draws), ref in zip(allc, refs):
            res = compare(ref, model_run(draws, rule))
            for k in KEYS:
                acc[k] += res[k]
        vals = sum(acc[k] for k in ("id", "pcoord", "fragz", "fragw", "smooth", "noperspective", "flat"))
        print(f"| {label} | {acc['coverage']} | {acc['z24']} | {acc['pcoord']} | {acc['smooth']} | {acc['noperspective']} | {vals} | {acc['pixels']} |")
    print(f"\n{time.time() - t0:.1f} s; {'MISMATCHES: ' + str(bad) if bad else 'model == llvmpipe on every pixel'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
