"""Model of Mesa 22.3.6 llvmpipe's line drawing (moderngl LINES, LINE_STRIP, LINE_LOOP, ctx.line_width) and of
the wireframe mode (ctx.wireframe = True: glPolygonMode(GL_FRONT_AND_BACK, GL_LINE)), checked bit-exactly
against llvmpipe.

Standalone: numpy + moderngl only. Every case draws lines into two RGBA32F targets, (gl_FragCoord.xyzw) and
(smooth varying, noperspective varying, flat varying, gl_FrontFacing ? 1 : -1), plus a Z24 depth buffer in
the depth cases, then draws the same geometry again with additive blending to count the fragments of every
pixel, and compares every pixel with the model below. Then the ablations: plausible wrong rules, same data.

    python lines.py            # full run
    python lines.py --quick    # fewer lines / configurations (seconds)
    options: --seed N (another random campaign), --no-ablations, --verbose (every case's row)

Sources (mesa-22.3.6-1+deb12u1): src/gallium/drivers/llvmpipe/lp_setup_line.c (try_setup_line: the whole
aliased-line rule), lp_setup_vbuf.c (strip / loop order), lp_bld_interp.c (per-pixel FMA evaluation),
lp_state_rasterizer.c (when the draw pipeline runs), lp_context.c (wide-line threshold), lp_screen.c (width
range), src/gallium/auxiliary/draw/draw_pipe_clip.c (do_clip_line, do_clip_tri edge flags, emit_poly),
draw_pipe_cull.c, draw_pipe_offset.c, draw_pipe_unfilled.c, draw_pipe_validate.c, draw_decompose_tmp.h,
src/util/u_math.h (util_iround), src/mesa/state_tracker/st_atom_rasterizer.c, src/mesa/main/lines.c.
See notes/llvmpipe-lines.md.
"""
from __future__ import annotations

import math
import sys
import time
import warnings

import numpy as np
import moderngl

F32 = np.float32
F64 = np.float64
QUICK = "--quick" in sys.argv
warnings.simplefilter("ignore", RuntimeWarning)
W, H = 64, 64
POINTS_, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 0, 1, 2, 3, 4, 5, 6
FIRST, LAST = 0x8E4D, 0x8E4E
MODE_NAME = {LINES: "LINES", LINE_STRIP: "LINE_STRIP", LINE_LOOP: "LINE_LOOP", TRIANGLES: "TRIANGLES",
             TRIANGLE_STRIP: "TRI_STRIP", TRIANGLE_FAN: "TRI_FAN"}
BACKGROUND = F32(-7.0)
INT_MIN = -(1 << 31)


def f32(x):
    return F32(x)


def fma(a, b, c):
    """float32 fused multiply-add through float64 (the product of two float32 is exact in float64)."""
    return (np.asarray(a, F64) * np.asarray(b, F64) + np.asarray(c, F64)).astype(F32)


# --------------------------------------------------------------------------
# rules that the ablations switch (a set of names; empty = the model)
# --------------------------------------------------------------------------
RULE = set()


def iround(f):
    """util_iround (src/util/u_math.h:158-177), the x86-64 branch: f >= 0 ? (int)(f + 0.5f) : (int)(f - 0.5f),
    the add in float32, the cast a truncation (cvttss2si: NaN / out of range -> INT_MIN)."""
    f = f32(f)
    if "snap_half_even" in RULE:
        g = np.rint(f)
        return int(g) if np.isfinite(g) and abs(g) < 2 ** 31 else INT_MIN
    g = f32(f + f32(0.5)) if f >= 0 else f32(f - f32(0.5))
    if not np.isfinite(g) or abs(g) >= 2 ** 31:
        return INT_MIN
    return int(g)                                   # Python int() truncates toward zero, like the C cast


def sign(x):                                        # lp_setup_line.c:266-270
    return bool(x >= 0)


def fracf(x):                                       # lp_setup_line.c:275-279
    return f32(x - np.floor(x))


# --------------------------------------------------------------------------
# vertices
# --------------------------------------------------------------------------
class Vert:
    """A post-vertex-shader vertex: clip position, window position (x, y, z, 1/w) as llvmpipe's setup gets it,
    varyings s (smooth), n (noperspective), f (flat), the draw module's edge flag."""
    __slots__ = ("clip", "win", "s", "n", "f", "edge", "new")

    def __init__(self, clip, win, s, n, f, edge=True, new=False):
        self.clip, self.win, self.s, self.n, self.f, self.edge, self.new = clip, win, s, n, f, edge, new

    def copy(self):
        return Vert(self.clip, tuple(self.win), self.s, self.n, self.f, self.edge, self.new)


class Viewport:
    def __init__(self, w=W, h=H, near=0.0, far=1.0):
        self.sx, self.tx = f32(w / 2), f32(w / 2)
        self.sy, self.ty = f32(h / 2), f32(h / 2)
        self.sz = f32(0.5 * (F64(f32(far)) - F64(f32(near))))
        self.tz = f32(0.5 * (F64(f32(near)) + F64(f32(far))))


def window_jit(p, vp):
    """The draw module's JIT viewport transform of a shaded vertex (draw_llvm.c): fma(x * (1/w), scale, trans)."""
    x, y, z, w = p
    oow = f32(f32(1) / w)
    return (fma(f32(x * oow), vp.sx, vp.tx), fma(f32(y * oow), vp.sy, vp.ty), fma(f32(z * oow), vp.sz, vp.tz), oow)


def window_c(p, vp):
    """A clipper-made vertex (draw_pipe_clip.c interp, l.163-175): pos * oow * scale + trans, each step rounded."""
    x, y, z, w = p
    oow = f32(f32(1) / w)
    return (f32(f32(f32(x * oow) * vp.sx) + vp.tx), f32(f32(f32(y * oow) * vp.sy) + vp.ty),
            f32(f32(f32(z * oow) * vp.sz) + vp.tz), oow)


# --------------------------------------------------------------------------
# clipping (draw_pipe_clip.c)
# --------------------------------------------------------------------------
PLANES = np.array([[-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [0, 0, -1, 1]], F32)


def outcode(p, clip_z=True):
    """draw_llvm.c generate_clipmask: unordered compares (NaN sets every bit)."""
    x, y, z, w = p
    m = (not x <= w) | (not x + w >= 0) << 1 | (not y <= w) << 2 | (not y + w >= 0) << 3
    if clip_z:
        m |= (not z + w >= 0) << 4 | (not z <= w) << 5
    return int(m)


def dot4(v, p):                                      # draw_pipe_clip.c:295-299, left to right
    s = f32(v[0] * p[0]); s = f32(s + f32(v[1] * p[1])); s = f32(s + f32(v[2] * p[2]))
    return f32(s + f32(v[3] * p[3]))


def lerp(t, out, inn):                               # LINTERP(T, OUT, IN) = OUT + T * (IN - OUT)
    return f32(out + f32(t * f32(inn - out)))


def interp(t, out, inn, vp):
    """draw_pipe_clip.c interp (l.134-210): clip position and perspective varyings with t; window position in C;
    noperspective varyings with t recomputed on x/w (or y/w); flat varyings left for copy_flat."""
    clip = tuple(lerp(t, out.clip[c], inn.clip[c]) for c in range(4))
    win = window_c(clip, vp)
    s = lerp(t, out.s, inn.s)
    tn = t
    if "nopersp_with_t" not in RULE:
        for k in range(2):
            if inn.clip[k] != out.clip[k]:
                ic = f32(inn.clip[k] / inn.clip[3]); oc = f32(out.clip[k] / out.clip[3])
                dc = f32(clip[k] / clip[3])
                tn = f32(f32(dc - oc) / f32(ic - oc))
                break
    n = lerp(tn, out.n, inn.n)
    return Vert(clip, win, s, n, F32(np.nan), True, True)


def clip_line(v0, v1, vp, clip_z=True, prov_first=False):
    """draw_pipe_clip.c clip_line / do_clip_line (l.565-644, 696-711). Returns (v0', v1') or None."""
    c0, c1 = outcode(v0.clip, clip_z), outcode(v1.clip, clip_z)
    if not (c0 | c1):
        return v0, v1
    if c0 & c1:
        return None
    mask = c0 | c1
    t0 = t1 = F32(0)
    while mask:
        pi = (mask & -mask).bit_length() - 1
        dp0, dp1 = dot4(v0.clip, PLANES[pi]), dot4(v1.clip, PLANES[pi])
        if not (np.isfinite(dp0) and np.isfinite(dp1)):
            return None
        if dp1 < 0:
            t = f32(dp1 / f32(dp1 - dp0)); t1 = t1 if t1 > t else t      # MAX2(t1, t)
        if dp0 < 0:
            t = f32(dp0 / f32(dp0 - dp1)); t0 = t0 if t0 > t else t
        if f32(t0 + t1) >= 1:
            return None
        mask &= ~(1 << pi)
    prov = v0 if prov_first else v1
    r0, r1 = v0, v1
    if c0:                                          # both new vertices from the two original ones
        r0 = interp(t0, v0, v1, vp); r0.f = prov.f  # (l.615-641); copy_flat from the provoking vertex
    if c1:
        r1 = interp(t1, v1, v0, vp); r1.f = prov.f
    return r0, r1


# --------------------------------------------------------------------------
# llvmpipe's line setup (lp_setup_line.c try_setup_line) and rasterization
# --------------------------------------------------------------------------
def line_fragments(v1, v2, line_width, prov_first, frontfacing=True):
    """One line from v1 to v2 (setup vertices in the order setup->line gets them). Returns a dict of
    per-fragment arrays (px, py, fx, fy, fz, fw, s, n, f, face) or None."""
    x1, y1 = v1.win[0], v1.win[1]
    x2, y2 = v2.win[0], v2.win[1]
    width = max(F32(1), F32(line_width))                       # l.290 MAX2(1.0, line_width)
    dx = f32(x1 - x2); dy = f32(y1 - y2)                      # l.318-320
    area = f32(f32(dx * dx) + f32(dy * dy))
    if area == 0:
        return None
    ooa = f32(F32(1) / area)                                   # l.327
    info_dx, info_dy = dx, dy
    half = F32(0.5)
    x_off = y_off = x_off_end = y_off_end = F32(0)
    x1diff = f32(f32(x1 - np.floor(x1)) - half); y1diff = f32(f32(y1 - np.floor(y1)) - half)   # l.354-357
    x2diff = f32(f32(x2 - np.floor(x2)) - half); y2diff = f32(f32(y2 - np.floor(y2)) - half)
    fixed_width = iround(width) * 256                          # l.360
    if "width_trunc" in RULE:
        fixed_width = int(width) * 256
    if "width_exact" in RULE:
        fixed_width = int(round(float(width) * 256))
    xmajor = abs(dx) >= abs(dy) if "ymajor_ties" not in RULE else abs(dx) > abs(dy)
    no_diamond = "no_diamond" in RULE
    a1, a2 = v1, v2                                            # info.v1 / info.v2: the order before any swap
    if xmajor:
        dydx = f32(dy / dx)
        if y2diff == -0.5 and dy < 0:                          # l.370-372
            y2diff = F32(0.5)
        if f32(abs(x1diff) + abs(y1diff)) < 0.5:              # l.377-387 diamond exit, start
            draw_start = True
        elif sign(x1diff) == sign(-dx):
            draw_start = False
        elif sign(-y1diff) != sign(dy):
            draw_start = True
        else:
            yi = f32(fracf(y1) + f32(x1diff * dydx))
            draw_start = bool(yi < 1.0 and yi > 0.0)
        if f32(abs(x2diff) + abs(y2diff)) < 0.5:              # l.392-402 end
            draw_end = False
        elif sign(x2diff) != sign(-dx):
            draw_end = False
        elif sign(-y2diff) == sign(dy):
            draw_end = True
        else:
            yi = f32(fracf(y2) + f32(x2diff * dydx))
            draw_end = bool(yi < 1.0 and yi > 0.0)
        will_draw_start = sign(-x1diff) != sign(dx)           # l.406-407
        will_draw_end = (sign(x2diff) == sign(-dx)) or x2diff == 0
        if no_diamond:
            draw_start, draw_end = will_draw_start, will_draw_end
        info_dx = f32(info_dx * f32(F32(1) + f32(dydx * dydx)))    # l.410-411
        info_dy = F32(0)
        if "attr_page_formula" in RULE:                   # dadx = (a1 - a2) / dx: info.dx = dx*dx*ooa... as 1/dx
            info_dx, ooa = F32(1), f32(F32(1) / dx)
        if "attr_true_slope" in RULE:
            info_dx, info_dy = dx, dy
        swapped = dx < 0
        if dx < 0:                                             # l.413-429
            v1, v2 = v2, v1
            dx, dy = -dx, -dy
            if will_draw_start != draw_start:
                x_off_end = f32(F64(-x1diff) - 0.5); y_off_end = f32(x_off_end * dydx)
            if will_draw_end != draw_end:
                x_off = f32(F64(-x2diff) - 0.5); y_off = f32(x_off * dydx)
        else:                                                  # l.430-440
            if will_draw_start != draw_start:
                x_off = f32(F64(-x1diff) + 0.5); y_off = f32(x_off * dydx)
            if will_draw_end != draw_end:
                x_off_end = f32(F64(-x2diff) + 0.5); y_off_end = f32(x_off_end * dydx)
        sx1 = snap(v1.win[0], x_off); sx2 = snap(v2.win[0], x_off_end)
        sy1 = snap(v1.win[1], y_off); sy2 = snap(v2.win[1], y_off_end)
        hw = fixed_width // 2
        X = [sx1, sx2, sx2, sx1]                               # l.443-451
        Y = [sy1 - hw, sy2 - hw, sy2 + hw, sy1 + hw]
    else:
        dxdy = f32(dx / dy)
        if x2diff == -0.5 and dx < 0:                          # l.461-463
            x2diff = F32(0.5)
        if f32(abs(x1diff) + abs(y1diff)) < 0.5:              # l.468-478
            draw_start = True
        elif sign(-y1diff) == sign(dy):
            draw_start = False
        elif sign(x1diff) != sign(-dx):
            draw_start = True
        else:
            xi = f32(fracf(x1) + f32(y1diff * dxdy))
            draw_start = bool(xi < 1.0 and xi > 0.0)
        if f32(abs(x2diff) + abs(y2diff)) < 0.5:              # l.483-493
            draw_end = False
        elif sign(-y2diff) != sign(dy):
            draw_end = False
        elif sign(x2diff) == sign(-dx):
            draw_end = True
        else:
            xi = f32(fracf(x2) + f32(y2diff * dxdy))
            draw_end = bool(xi < 1.0 and (xi > 0.0 if "ymajor_end_gt" in RULE else xi >= 0.0))  # >= (l.492)
        will_draw_start = sign(y1diff) == sign(dy)             # l.497-498
        will_draw_end = (sign(-y2diff) == sign(dy)) or y2diff == 0
        if no_diamond:
            draw_start, draw_end = will_draw_start, will_draw_end
        info_dx = F32(0)                                       # l.501-502
        info_dy = f32(info_dy * f32(F32(1) + f32(dxdy * dxdy)))
        if "attr_page_formula" in RULE:
            info_dy, ooa = F32(1), f32(F32(1) / dy)
        if "attr_true_slope" in RULE:
            info_dx, info_dy = dx, dy
        swapped = dy > 0
        if dy > 0:                                             # l.504-520
            v1, v2 = v2, v1
            dx, dy = -dx, -dy
            if will_draw_start != draw_start:
                y_off_end = f32(F64(-y1diff) + 0.5); x_off_end = f32(y_off_end * dxdy)
            if will_draw_end != draw_end:
                y_off = f32(F64(-y2diff) + 0.5); x_off = f32(y_off * dxdy)
        else:                                                  # l.521-531
            if will_draw_start != draw_start:
                y_off = f32(F64(-y1diff) - 0.5); x_off = f32(y_off * dxdy)
            if will_draw_end != draw_end:
                y_off_end = f32(F64(-y2diff) - 0.5); x_off_end = f32(y_off_end * dxdy)
        sx1 = snap(v1.win[0], x_off); sx2 = snap(v2.win[0], x_off_end)
        sy1 = snap(v1.win[1], y_off); sy2 = snap(v2.win[1], y_off_end)
        hw = fixed_width // 2
        X = [sx1 - hw, sx2 - hw, sx2 + hw, sx1 + hw]           # l.534-542
        Y = [sy1, sy2, sy2, sy1]
    cov = coverage(X, Y)
    if cov is None:
        return None
    px, py = cov
    fl1, fl2 = a1, a2
    if "flat_after_swap" in RULE and swapped:
        fl1, fl2 = v1, v2
    if "a0_after_swap" in RULE and swapped:
        a1, a2, info_dx, info_dy = v1, v2, -info_dx, -info_dy
    return fragment_values(px, py, a1, a2, info_dx, info_dy, ooa, fl1.f if prov_first else fl2.f, frontfacing)


def snap(v, off):
    """subpixel_snap(v + off - pixel_offset) (lp_setup_line.c:237-241): float32 add, subtract 0.5, * 256,
    util_iround."""
    return iround(f32(f32(f32(v + off) - F32(0.5)) * F32(256)))


def coverage(X, Y):
    """The four planes of the parallelogram (l.546-684): bounding box, then the same edge test and fill rule as
    triangles, every pixel centre of the framebuffer (pixel (px, py) at fixed point (256 px, 256 py))."""
    bx0 = (min(X) + 255) >> 8; bx1 = ((max(X) + 255) >> 8) - 1
    by0 = (min(Y) + 255) >> 8; by1 = ((max(Y) + 255) >> 8) - 1
    if "bbox_whole_framebuffer" in RULE:             # the edge tests alone decide
        bx0, by0, bx1, by1 = 0, 0, W - 1, H - 1
    bx0, by0 = max(bx0, 0), max(by0, 0)
    bx1, by1 = min(bx1, W - 1), min(by1, H - 1)
    if bx0 > bx1 or by0 > by1:
        return None
    py, px = np.mgrid[by0:by1 + 1, bx0:bx1 + 1]
    px = px.ravel().astype(np.int64); py = py.ravel().astype(np.int64)
    inside = np.ones(px.shape, bool)
    for i in range(4):
        j = (i + 1) % 4
        dcdx, dcdy = Y[i] - Y[j], X[i] - X[j]
        c = dcdx * X[i] - dcdy * Y[i]
        if "no_fill_rule" not in RULE and (dcdx < 0 or (dcdx == 0 and dcdy > 0)):
            c += 1
        inside &= (c - dcdx * 256 * px + dcdy * 256 * py) > 0
    if not inside.any():
        return None
    return px[inside], py[inside]


def linear_coef(a1, a2, x1, y1, info_dx, info_dy, ooa):
    """lp_setup_line.c linear_coef (l.80-98): C float32, no FMA; a0 at the centre of pixel (0, 0)."""
    da21 = f32(a1 - a2)
    dadx = f32(f32(da21 * info_dx) * ooa)
    dady = f32(f32(da21 * info_dy) * ooa)
    a0 = f32(a1 - f32(f32(dadx * f32(x1 - F32(0.5))) + f32(dady * f32(y1 - F32(0.5)))))
    return a0, dadx, dady


def evaluate(coef, px, py):
    """lp_bld_interp.c:409-410: a = fma(dady, y, fma(dadx, x, a0)) with the integer pixel coordinates."""
    a0, dadx, dady = coef
    x = px.astype(F32); y = py.astype(F32)
    if "interp_no_fma" in RULE:
        return (a0 + dadx * x + dady * y).astype(F32)
    return fma(dady, y, fma(dadx, x, a0))


def fragment_values(px, py, a1, a2, info_dx, info_dy, ooa, f, frontfacing):
    x1, y1 = a1.win[0], a1.win[1]
    cz = linear_coef(a1.win[2], a2.win[2], x1, y1, info_dx, info_dy, ooa)
    cw = linear_coef(a1.win[3], a2.win[3], x1, y1, info_dx, info_dy, ooa)
    cs = linear_coef(f32(a1.s * a1.win[3]), f32(a2.s * a2.win[3]), x1, y1, info_dx, info_dy, ooa)   # perspective_coef
    cn = linear_coef(a1.n, a2.n, x1, y1, info_dx, info_dy, ooa)
    z = (evaluate(cz, px, py) + F32(0)).astype(F32)    # + the polygon offset slot a0[0].x, 0 for lines (l.440-447)
    w = evaluate(cw, px, py)
    s = (evaluate(cs, px, py) * (F32(1) / w).astype(F32)).astype(F32)
    n = evaluate(cn, px, py)
    # f: constant_coef from info->v1 (first) / info->v2 (last), the order before the swap (l.182-194)
    return dict(px=px, py=py, fx=(px.astype(F32) + F32(0.5)), fy=(py.astype(F32) + F32(0.5)), fz=z, fw=w, s=s,
                n=n, f=np.full(px.shape, f, F32), face=np.full(px.shape, F32(1 if frontfacing else -1)))


# --------------------------------------------------------------------------
# primitive assembly (lp_setup_vbuf.c:404-431 and :196-223 indexed; draw_decompose_tmp.h:70-95 on the
# pipeline path: the same order)
# --------------------------------------------------------------------------
def line_order(mode, count):
    if mode == LINES:
        return [(2 * k, 2 * k + 1) for k in range(count // 2)]
    pairs = [(i - 1, i) for i in range(1, count)]
    if mode == LINE_LOOP and count >= 2:
        pairs.append((count - 1, 0))
    return pairs


def triangle_order(mode, count, provoking):
    """draw_decompose_tmp.h:97-163 (the pipeline path wireframe takes): triangle k's vertices as emitted."""
    out = []
    if mode == TRIANGLES:
        return [(3 * k, 3 * k + 1, 3 * k + 2) for k in range(count // 3)]
    for k in range(max(count - 2, 0)):
        odd = k & 1
        if mode == TRIANGLE_STRIP:
            out.append((k, k + 1 + odd, k + 2 - odd) if provoking == FIRST else (k + odd, k + 1 - odd, k + 2))
        else:
            out.append((k + 1, k + 2, 0) if provoking == FIRST else (0, k + 1, k + 2))
    return out


class State:
    def __init__(self, width=1.0, provoking=LAST, cull=None, front="ccw", offset=(0.0, 0.0), depth=False,
                 clamp=False, wire=False):
        self.width = F32(width)
        self.provoking, self.cull, self.front, self.depth, self.clamp, self.wire = provoking, cull, front, depth, clamp, wire
        self.factor, self.units = F32(offset[0]), F32(offset[1])
        self.offset_on = bool(self.factor != 0 or self.units != 0)
        # draw_pipe_offset.c:188: (float)(offset_units * draw->mrd * 2), mrd = 1/(2^24 - 1) for Z24, in double
        self.units_draw = F32(F64(self.units) * (1.0 / ((1 << 24) - 1)) * 2)

    @property
    def line_width(self):
        """st_atom_rasterizer.c:246: CLAMP(ctx->Line.Width, MinLineWidth 1, MaxLineWidth 255) (lp_screen.c:439-450)."""
        w = self.width                                   # CLAMP(X, MIN, MAX) = X > MIN ? (X > MAX ? MAX : X) : MIN
        return (F32(255) if w > 255 else w) if w > 1 else F32(1)

    def describe(self):
        s = f"w={float(self.width):g}"
        if self.provoking == FIRST:
            s += " FIRST"
        if self.cull:
            s += f" cull={self.cull}"
        if self.front != "ccw":
            s += f" front={self.front}"
        if self.offset_on:
            s += f" offset=({float(self.factor):g},{float(self.units):g})"
        if self.depth:
            s += " depth"
        return s


def make_verts(pos, s, n, f, vp, used=None):
    used = range(len(pos)) if used is None else sorted(set(int(i) for i in used) - {0xFFFFFFFF})
    return {i: Vert(tuple(F32(c) for c in pos[i]), window_jit(tuple(F32(c) for c in pos[i]), vp), F32(s[i]),
                    F32(n[i]), F32(f[i])) for i in used}


def model_lines(verts, mode, st, vp, indices=None):
    """LINES / LINE_STRIP / LINE_LOOP: the list of setup lines (v1, v2, frontfacing) in draw order."""
    prov_first = st.provoking == FIRST
    seq = list(range(len(verts))) if indices is None else list(indices)
    out = []
    # primitive restart: moderngl enables GL_PRIMITIVE_RESTART with index 0xFFFFFFFF (moderngl.cpp:9013-9018);
    # Mesa then restarts only 4-byte index draws (main/enable.c:52-73: _PrimitiveRestart[i] needs the index
    # to fit the index size), so 0xFFFF in a 2-byte index buffer is an ordinary vertex
    restart = indices is not None and np.asarray(indices).dtype == np.uint32
    runs, cur = [], []
    for i in seq:
        if restart and i == 0xFFFFFFFF:
            runs.append(cur); cur = []
        else:
            cur.append(i)
    runs.append(cur)
    for run in runs:
        for a, b in line_order(mode, len(run)):
            r = clip_line(verts[run[a]], verts[run[b]], vp, not st.clamp, prov_first)
            if r is not None:
                out.append((r[0], r[1], True))
    return out


# --------------------------------------------------------------------------
# wireframe: the draw pipeline clip -> cull -> offset -> flatshade -> unfilled (draw_pipe_validate.c:142-280)
# --------------------------------------------------------------------------
EF0, EF1, EF2 = 1, 2, 4


def clip_tri(tri, vp, prov_first, clip_z=True):
    """do_clip_tri (draw_pipe_clip.c:344-562) with edge flags; returns a list of (v0, v1, v2, flags)."""
    codes = [outcode(v.clip, clip_z) for v in tri]
    if not (codes[0] | codes[1] | codes[2]):
        return [(tri[0], tri[1], tri[2], EF0 | EF1 | EF2)]
    if codes[0] & codes[1] & codes[2]:
        return []
    mask = codes[0] | codes[1] | codes[2]
    inl = list(tri); ine = [True, True, True]
    while mask and len(inl) >= 3:
        pi = (mask & -mask).bit_length() - 1
        mask &= ~(1 << pi)
        prev, eprev = inl[0], ine[0]
        dprev = dot4(prev.clip, PLANES[pi])
        if not np.isfinite(dprev):
            return []
        n = len(inl)
        inl.append(inl[0]); ine.append(ine[0])
        outl, oute = [], []
        for i in range(1, n + 1):
            cur, ecur = inl[i], ine[i]
            d = dot4(cur.clip, PLANES[pi])
            if not np.isfinite(d):
                return []
            if dprev >= 0:
                oute.append(eprev); outl.append(prev)
                diff = d < 0
            else:
                diff = not d < 0
            if diff:
                denom = f32(d - dprev)
                if d < 0:
                    nv = interp(f32(d / denom), cur, prev, vp) if -d < dprev else interp(f32(-dprev / denom), prev, cur, vp)
                    nv.edge = "wire_clip_edges" in RULE  # an edge along a frustum plane is not drawn (l.485-494)
                    oute.append(eprev)
                else:
                    nv = interp(f32(-dprev / denom), prev, cur, vp) if -dprev < d else interp(f32(d / denom), cur, prev, vp)
                    nv.edge = prev.edge
                    oute.append(eprev)
                outl.append(nv)
            prev, eprev, dprev = cur, ecur, d
        inl, ine = outl, oute
    if len(inl) < 3:
        return []
    pv = tri[0] if prov_first else tri[2]
    if inl[0] is not pv:                              # dup_vert + copy_flat (l.534-556)
        d = inl[0].copy(); d.f = pv.f; inl[0] = d
    ef, em, el = (EF0, EF1, EF2) if prov_first else (EF2, EF0, EF1)   # emit_poly (l.217-292)
    if not ine[0]:
        ef = 0
    flags = ef | em
    out = []
    nn = len(inl)
    for i in range(2, nn):
        tv = (inl[0], inl[i - 1], inl[i]) if prov_first else (inl[i - 1], inl[i], inl[0])
        if not ine[i - 1]:
            flags &= ~em
        if i == nn - 1 and ine[i]:
            flags |= el
        out.append((tv[0], tv[1], tv[2], flags))
        flags = em
    return out


def model_wireframe(verts, mode, st, vp):
    prov_first = st.provoking == FIRST
    out = []
    for tri in triangle_order(mode, len(verts), st.provoking):
        tv = [verts[i] for i in tri]
        for v0, v1, v2, flags in clip_tri(tv, vp, prov_first, not st.clamp):
            # cull stage (draw_pipe_cull.c:59-101): det on window x, y; zero det counts as back facing
            ex = f32(v0.win[0] - v2.win[0]); ey = f32(v0.win[1] - v2.win[1])
            fx = f32(v1.win[0] - v2.win[0]); fy = f32(v1.win[1] - v2.win[1])
            det = f32(f32(ex * fy) - f32(ey * fx))
            # GL's CCW in a y-up FBO is det > 0; st_atom_rasterizer.c inverts front_ccw for FBOs
            front_ccw = st.front != "ccw"
            if det != 0:
                face = "front" if ((det < 0) == front_ccw) else "back"
            else:
                face = "back"
                if "wire_cull_zero" in RULE:
                    continue
            if st.cull in (face, "front_and_back"):
                continue
            tri3 = [v0, v1, v2]
            if st.offset_on and "wire_no_offset" not in RULE:   # draw_pipe_offset.c:61-124, per vertex
                ez = f32(v0.win[2] - v2.win[2]); fz = f32(v1.win[2] - v2.win[2])
                inv_det = f32(F32(1) / det)
                a = f32(f32(ey * fz) - f32(ez * fy)); b = f32(f32(ez * fx) - f32(ex * fz))
                dzdx = abs(f32(a * inv_det)); dzdy = abs(f32(b * inv_det))
                mult = f32((dzdx if dzdx > dzdy else dzdy) * st.factor)
                zoff = f32(st.units_draw + mult)
                new = []
                for v in tri3:
                    c = v.copy(); z = f32(v.win[2] + zoff)
                    if "wire_offset_unclamped" not in RULE:   # SATURATE = CLAMP(X, 0, 1) (util/macros.h:343-346):
                        z = (F32(1) if z > 1 else z) if z > 0 else F32(0)   # X > 0 ? (X > 1 ? 1 : X) : 0, NaN -> 0
                        if "wire_saturate_keeps_nan" in RULE and np.isnan(zoff):
                            z = F32(np.nan)
                    c.win = (v.win[0], v.win[1], z, v.win[3]); new.append(c)
                tri3 = new
            # flatshade stage: the provoking vertex's flat varyings onto the three (draw_pipe_flatshade.c)
            pv = tri3[0] if prov_first else tri3[2]
            tri3 = [v if v is pv else _with_flat(v, pv.f) for v in tri3]
            # unfilled stage (draw_pipe_unfilled.c:63-86, 136-163): the face, then edges 2-0, 0-1, 1-2
            is_front = (not front_ccw and det > 0) or (front_ccw and det < 0)
            if "wire_facing_true" in RULE:
                is_front = True
            a0, a1, a2 = tri3
            if "wire_edges_reversed" in RULE:
                edges = [(EF2, a0, a2), (EF0, a1, a0), (EF1, a2, a1)]
            elif "wire_edge_order_012" in RULE:
                edges = [(EF0, a0, a1), (EF1, a1, a2), (EF2, a2, a0)]
            else:
                edges = [(EF2, a2, a0), (EF0, a0, a1), (EF1, a1, a2)]
            for bit, p, q in edges:
                if flags & bit and p.edge:
                    out.append((p, q, is_front))
    return out


def _with_flat(v, f):
    c = v.copy(); c.f = f
    return c


def model_draw(pos, s, n, f, mode, st, vp, indices=None):
    verts = make_verts(pos, s, n, f, vp, indices)
    if mode in (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN):
        assert st.wire
        lines = model_wireframe(verts, mode, st, vp)
    else:
        lines = model_lines(verts, mode, st, vp, indices)
    frags = []
    for v1, v2, face in lines:
        fr = line_fragments(v1, v2, st.line_width, st.provoking == FIRST, face)
        if fr is not None:
            frags.append(fr)
    return frags


def to_z24(z):
    zc = np.where(z < F32(1), z, F32(1)).astype(F32)          # minps / maxps (NaN -> the constant)
    zc = np.where(zc > F32(0), zc, F32(0)).astype(F32)
    return np.rint((zc * F32(16777215)).astype(F32)).astype(np.int64)


def model_run(draws):
    """draws: list of (pos, s, n, f, mode, State[, indices]). Returns (o0, o1, count, z24)."""
    o0 = np.full((H, W, 4), BACKGROUND, F32); o1 = np.full((H, W, 4), BACKGROUND, F32)
    cnt = np.zeros((H, W), np.int64); zb = np.full((H, W), 0xFFFFFF, np.int64)
    for d in draws:
        pos, s, n, f, mode, st = d[:6]
        idx = d[6] if len(d) > 6 else None
        for fr in model_draw(pos, s, n, f, mode, st, Viewport(), idx):
            px, py = fr["px"], fr["py"]
            np.add.at(cnt, (py, px), 1)
            keep = np.ones(px.shape, bool)
            if st.depth:
                z24 = to_z24(fr["fz"])
                keep = z24 < zb[py, px]
                zb[py[keep], px[keep]] = z24[keep]
            px, py = px[keep], py[keep]
            o0[py, px] = np.stack([fr[k][keep] for k in ("fx", "fy", "fz", "fw")], -1)
            o1[py, px] = np.stack([fr[k][keep] for k in ("s", "n", "f", "face")], -1)
    return o0, o1, cnt, zb


# --------------------------------------------------------------------------
# llvmpipe
# --------------------------------------------------------------------------
VS = """#version 330
in vec4 in_pos; in float in_s; in float in_n; in float in_f;
out float v_s; noperspective out float v_n; flat out float v_f;
void main() { gl_Position = in_pos; v_s = in_s; v_n = in_n; v_f = in_f; }"""
FS = """#version 330
in float v_s; noperspective in float v_n; flat in float v_f;
layout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1;
void main() { o0 = gl_FragCoord; o1 = vec4(v_s, v_n, v_f, gl_FrontFacing ? 1.0 : -1.0); }"""
FS_COUNT = """#version 330
in float v_s; noperspective in float v_n; flat in float v_f;
layout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1;
void main() { o0 = vec4(1.0, 0.0, 0.0, 0.0); o1 = vec4(v_s, v_n, v_f, 0.0); }"""


class GL:
    def __init__(self):
        self.ctx = ctx = moderngl.create_standalone_context(backend="egl", require=330)
        self.prog = ctx.program(vertex_shader=VS, fragment_shader=FS)
        self.count = ctx.program(vertex_shader=VS, fragment_shader=FS_COUNT)
        self.t0 = ctx.texture((W, H), 4, dtype="f4")
        self.t1 = ctx.texture((W, H), 4, dtype="f4")
        self.rb = ctx.depth_renderbuffer((W, H))
        self.fbo = ctx.framebuffer([self.t0, self.t1], self.rb)

    def _draw(self, prog, draws):
        ctx = self.ctx
        for d in draws:
            pos, s, n, f, mode, st = d[:6]
            idx = d[6] if len(d) > 6 else None
            ctx.line_width = float(st.width)
            ctx.provoking_vertex = st.provoking
            ctx.wireframe = st.wire
            ctx.front_face = st.front
            ctx.polygon_offset = (float(st.factor), float(st.units))
            ctx.depth_clamp_range = (0.0, 1.0) if st.clamp else None
            if st.cull:
                ctx.enable(moderngl.CULL_FACE); ctx.cull_face = st.cull
            else:
                ctx.disable(moderngl.CULL_FACE)
            data = np.zeros(len(pos), [("p", "f4", 4), ("s", "f4"), ("n", "f4"), ("f", "f4")])
            data["p"], data["s"], data["n"], data["f"] = pos, s, n, f
            buf = ctx.buffer(data.tobytes())
            ib = None if idx is None else ctx.buffer(np.asarray(idx).tobytes())
            vao = ctx.vertex_array(prog, [(buf, "4f 1f 1f 1f", "in_pos", "in_s", "in_n", "in_f")], ib,
                                   index_element_size=4 if idx is None else np.asarray(idx).itemsize)
            vao.render(mode)
            vao.release(); buf.release()
            if ib is not None:
                ib.release()
        ctx.wireframe = False; ctx.line_width = 1.0; ctx.provoking_vertex = LAST; ctx.front_face = "ccw"
        ctx.polygon_offset = (0.0, 0.0); ctx.depth_clamp_range = None; ctx.disable(moderngl.CULL_FACE)

    def run(self, draws):
        ctx = self.ctx
        self.fbo.use()
        ctx.viewport = (0, 0, W, H)
        self.fbo.clear(BACKGROUND, BACKGROUND, BACKGROUND, BACKGROUND, depth=1.0)
        depth = any(d[5].depth for d in draws)
        if depth:
            ctx.enable(moderngl.DEPTH_TEST); ctx.depth_func = "<"
        else:
            ctx.disable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND)
        self._draw(self.prog, draws)
        o0 = np.frombuffer(self.t0.read(), F32).reshape(H, W, 4).copy()
        o1 = np.frombuffer(self.t1.read(), F32).reshape(H, W, 4).copy()
        z = np.frombuffer(self.fbo.read(attachment=-1, components=1, dtype="f4"), F32).reshape(H, W).copy()
        # the count pass: every fragment adds 1 (no depth test)
        self.fbo.clear(0, 0, 0, 0, depth=1.0)
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND); ctx.blend_func = (moderngl.ONE, moderngl.ONE)
        ctx.blend_equation = moderngl.FUNC_ADD
        self._draw(self.count, draws)
        ctx.disable(moderngl.BLEND); ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)
        cnt = np.frombuffer(self.t0.read(), F32).reshape(H, W, 4)[..., 0].astype(np.int64)
        return o0, o1, cnt, z


def z24_to_read_float(z24):
    return (z24.astype(F64) * (1.0 / 0xFFFFFF)).astype(F32)


def same(a, b):
    return (a == b) | (np.isnan(a) & np.isnan(b))


KEYS = ["pixels", "count", "coverage", "xy", "z", "w", "smooth", "nopersp", "flat", "facing", "z24"]


def compare(ref, mod, depth):
    o0, o1, cnt, z = ref
    m0, m1, mc, mz = mod
    cr = o1[..., 3] != BACKGROUND
    cm = m1[..., 3] != BACKGROUND
    both = cr & cm
    r = {"pixels": int((cr | cm).sum()), "count": int((cnt != mc).sum()), "coverage": int((cr != cm).sum()),
         "xy": int((both & ~(same(o0[..., 0], m0[..., 0]) & same(o0[..., 1], m0[..., 1]))).sum()),
         "z": int((both & ~same(o0[..., 2], m0[..., 2])).sum()),
         "w": int((both & ~same(o0[..., 3], m0[..., 3])).sum()),
         "smooth": int((both & ~same(o1[..., 0], m1[..., 0])).sum()),
         "nopersp": int((both & ~same(o1[..., 1], m1[..., 1])).sum()),
         "flat": int((both & ~same(o1[..., 2], m1[..., 2])).sum()),
         "facing": int((both & (o1[..., 3] != m1[..., 3])).sum()),
         "z24": int((~same(z, z24_to_read_float(mz))).sum()) if depth else 0}
    return r


# --------------------------------------------------------------------------
# generators (window coordinates -> clip positions)
# --------------------------------------------------------------------------
# fractions of a pixel where the rules have corners: pixel centres, pixel edges, the diamond's tips
# (|dx| + |dy| = 0.5), odd multiples of 1/512 (where (x - 0.5) * 256 ends in .5: the snapping tie), 1 ulp-ish
# offsets either side of them
CORNERS = np.array([0.0, 0.5, 0.25, 0.75, 1 / 512, 3 / 512, 255 / 512, 257 / 512, 511 / 512, 1 / 256, 127 / 256,
                    129 / 256, 1 - 2 ** -12, 2 ** -12, 0.5 - 2 ** -12, 0.5 + 2 ** -12, 0.125, 0.375, 0.625, 0.875])


def to_clip(xw, yw, z, w):
    x = (np.asarray(xw, F64) - W / 2) / (W / 2); y = (np.asarray(yw, F64) - H / 2) / (H / 2)
    return (np.stack([x, y, z, np.ones_like(x)], 1) * np.asarray(w, F64)[:, None]).astype(F32)


def endpoints(r, n, kind):
    """(2n, 2) window positions of n segments."""
    if kind == "random":
        c = r.uniform(-4, W + 4, (n, 2)); L = r.uniform(0, 40, n); a = r.uniform(0, 2 * np.pi, n)
        return np.stack([c, c + np.stack([L * np.cos(a), L * np.sin(a)], 1)], 1).reshape(-1, 2)
    if kind == "corners":      # both endpoints on corner fractions of random pixels
        base = r.integers(2, W - 2, (2 * n, 2)).astype(F64)
        return base + CORNERS[r.integers(0, len(CORNERS), (2 * n, 2))]
    if kind == "short":        # 0 to 2.5 pixels long, corner fractions at one end
        a = r.integers(4, W - 4, (n, 2)).astype(F64) + CORNERS[r.integers(0, len(CORNERS), (n, 2))]
        d = np.where(r.random((n, 2)) < 0.5, r.uniform(-2.5, 2.5, (n, 2)),
                     CORNERS[r.integers(0, len(CORNERS), (n, 2))] * r.choice([-1, 1, 2, 3], (n, 2)))
        return np.stack([a, a + d], 1).reshape(-1, 2)
    if kind == "axis":         # horizontal, vertical, exact diagonals (|dx| == |dy|: the x-major tie), near them
        a = r.integers(4, W - 4, (n, 2)).astype(F64) + CORNERS[r.integers(0, len(CORNERS), (n, 2))]
        L = r.choice([0.5, 1, 1.5, 2, 3, 7.25, 12, 20.5, 33], n) * r.choice([-1, 1], n)
        t = r.integers(0, 6, n)
        d = np.stack([np.where(t == 1, 0, L), np.where(t == 0, 0, np.where(t == 3, -L, L))], 1)
        d[t == 4, 1] += 2 ** -10; d[t == 5, 0] += 2 ** -10
        return np.stack([a, a + d], 1).reshape(-1, 2)
    if kind == "border":       # endpoints on the viewport's edges, or just outside (clipped, width or not)
        e = r.uniform(-2, W + 2, (2 * n, 2))
        k = r.integers(0, 4, 2 * n)
        edge = np.choose(r.integers(0, 5, 2 * n), [np.zeros(2 * n), np.full(2 * n, W), np.full(2 * n, -0.3),
                                                     np.full(2 * n, W + 0.3), np.full(2 * n, W - 2 ** -10)])
        e[k == 0, 0] = edge[k == 0]; e[k == 1, 1] = edge[k == 1]
        return e
    raise ValueError(kind)


def gen_lines(r, n, kind):
    """(2n, 4) clip positions, plus varyings."""
    if kind in ("perspective", "clipped", "clip_far"):
        if kind == "perspective":
            ndc = r.uniform(-1, 1, (2 * n, 2)); w = r.uniform(0.3, 4, 2 * n); z = r.uniform(-1, 1, 2 * n)
        elif kind == "clipped":   # crossing x, y and the near/far planes, a few w < 0
            ndc = r.uniform(-3, 3, (2 * n, 2)); w = r.uniform(0.3, 3, 2 * n) * np.where(r.random(2 * n) < 0.1, -1, 1)
            z = r.uniform(-2, 2, 2 * n)
        else:                     # one end far outside
            ndc = np.concatenate([r.uniform(-0.9, 0.9, (n, 2)), r.uniform(-40, 40, (n, 2))], 1).reshape(-1, 2)
            w = r.uniform(0.5, 2, 2 * n); z = r.uniform(-1.2, 1.2, 2 * n)
        pos = (np.concatenate([ndc, z[:, None], np.ones((2 * n, 1))], 1) * w[:, None]).astype(F32)
    else:
        e = endpoints(r, n, kind)
        pos = to_clip(e[:, 0], e[:, 1], r.uniform(-1, 1, 2 * n), np.ones(2 * n))
    return pos


def gen_strip(r, n, kind):
    """n + 1 vertices of a strip: a random walk (window), or clip-space points crossing the planes."""
    if kind == "clipped":
        ndc = r.uniform(-1.6, 1.6, (n + 1, 2)); w = r.uniform(0.4, 3, n + 1); z = r.uniform(-1.4, 1.4, n + 1)
        return (np.concatenate([ndc, z[:, None], np.ones((n + 1, 1))], 1) * w[:, None]).astype(F32)
    p = [r.uniform(8, W - 8, 2)]
    for _ in range(n):
        step = r.uniform(-12, 12, 2)
        if kind == "corners":
            step = np.round(step) + CORNERS[r.integers(0, len(CORNERS), 2)] - CORNERS[r.integers(0, len(CORNERS), 2)]
        p.append(np.clip(p[-1] + step, -3, W + 3))
    p = np.array(p)
    if kind == "corners":
        p = np.floor(p[0]) + np.round((p - np.floor(p[0])) * 512) / 512
    return to_clip(p[:, 0], p[:, 1], r.uniform(-1, 1, n + 1), np.ones(n + 1))


def gen_triangles(r, n, kind):
    if kind == "random":
        ndc = r.uniform(-0.95, 0.95, (3 * n, 2)); w = np.ones(3 * n); z = r.uniform(-1, 1, 3 * n)
    elif kind == "small":
        c = r.uniform(-0.9, 0.9, (n, 1, 2)); sz = r.uniform(0.02, 0.3, (n, 1, 1))
        ndc = (c + sz * r.uniform(-1, 1, (n, 3, 2))).reshape(-1, 2); w = np.ones(3 * n); z = r.uniform(-1, 1, 3 * n)
    elif kind == "perspective":
        ndc = r.uniform(-0.95, 0.95, (3 * n, 2)); w = r.uniform(0.3, 4, 3 * n); z = r.uniform(-1, 1, 3 * n)
    elif kind == "clipped":
        ndc = r.uniform(-2.5, 2.5, (3 * n, 2)); w = r.uniform(0.5, 3, 3 * n); z = r.uniform(-1.8, 1.8, 3 * n)
    elif kind == "degenerate":   # collinear and repeated vertices: zero det
        a = r.uniform(-0.9, 0.9, (n, 2)); b = r.uniform(-0.9, 0.9, (n, 2)); t = r.uniform(-0.5, 1.5, (n, 1))
        c = np.where(r.random((n, 1)) < 0.5, a + np.round(t * 4) / 4 * (b - a), b)
        ndc = np.stack([a, b, c], 1).reshape(-1, 2); w = np.ones(3 * n); z = r.uniform(-1, 1, 3 * n)
    else:
        raise ValueError(kind)
    return (np.concatenate([ndc, z[:, None], np.ones((3 * n, 1))], 1) * w[:, None]).astype(F32)


def varyings(r, v):
    return (r.uniform(-10, 10, v).astype(F32), r.uniform(-10, 10, v).astype(F32), r.uniform(-100, 100, v).astype(F32))


# --------------------------------------------------------------------------
# the cases
# --------------------------------------------------------------------------
WIDTHS = [1.0, 2.0, 3.0, 1.5, 2.5, 2.7, 1.4999, 0.5, 4.0, 5.0, 7.3, 10.0, 9.5, 23.0, 300.0, float("nan"), 1e-30]


def cases(r):
    q = QUICK
    n = 12 if q else 30
    out = []

    def add(group, name, draws):
        out.append((group, name, draws))

    kinds = ["random", "corners", "short", "axis", "border", "perspective", "clipped", "clip_far"]
    widths = [1.0, 2.0, 3.0, 2.7] if q else WIDTHS
    for kind in kinds:                                             # 1. LINES: kinds x widths x provoking
        for wi, width in enumerate(widths):
            for prov in (LAST, FIRST):
                if q and prov == FIRST and wi % 2:
                    continue
                pos = gen_lines(r, n if width <= 3 else n // 2 if width <= 10 else 2, kind)
                add("LINES", f"{kind} {State(width, prov).describe()}",
                    [(pos, *varyings(r, len(pos)), LINES, State(width, prov))])
    for mode in (LINE_STRIP, LINE_LOOP):                           # 2. strips and loops
        for kind in ("random", "corners", "clipped"):
            for width in ((1.0, 3.0) if q else (1.0, 2.0, 3.0, 6.0)):
                for prov in (LAST, FIRST):
                    pos = gen_strip(r, n, kind)
                    add(MODE_NAME[mode], f"{kind} {State(width, prov).describe()}",
                        [(pos, *varyings(r, len(pos)), mode, State(width, prov))])
    for mode in (LINE_STRIP, LINE_LOOP, LINES):                    # 3. indexed, primitive restart
        pos = gen_strip(r, n, "random")
        idx = list(r.permutation(len(pos)))
        for k in sorted(r.choice(np.arange(2, len(idx) - 2), 3, replace=False))[::-1]:
            idx.insert(int(k), 0xFFFFFFFF)
        add("indexed", f"{MODE_NAME[mode]} 4-byte indices with 0xFFFFFFFF restarts",
            [(pos, *varyings(r, len(pos)), mode, State(1.0), np.array(idx, np.uint32))])
    # 2-byte indices: 0xFFFF is vertex 65535, no restart
    big = np.tile(np.array([[3.0, 3.0, 0.0, 1.0]], F32), (65536, 1))        # unused vertices: off screen
    strip = gen_strip(r, 8, "random"); used = list(range(8)) + [65535]
    big[used] = np.concatenate([strip[:8], strip[8:9]])
    idx16 = np.array([0, 1, 2, 3, 65535, 4, 5, 6, 7], np.uint16)
    add("indexed", "LINE_STRIP 2-byte indices through 0xFFFF (vertex 65535)",
        [(big, *varyings(r, len(big)), LINE_STRIP, State(2.0), idx16)])
    for kind in ("random", "perspective", "clipped"):              # 4. depth: Z24, depth test LESS
        for width in (1.0, 3.0):
            pos = gen_lines(r, n, kind)
            add("depth", f"{kind} {State(width, depth=True).describe()}",
                [(pos, *varyings(r, len(pos)), LINES, State(width, depth=True))])
        pos = gen_lines(r, n, "clipped")
        add("depth", f"{kind} w=1 depth_clamp_range (0, 1)",
            [(pos, *varyings(r, len(pos)), LINES, State(1.0, depth=True, clamp=True))])
    for i in range(3 if q else 8):                                 # 4b. NaN / Inf / huge coordinates, w = +Inf
        pos = gen_lines(r, n // 2, "perspective")
        for kk in r.integers(0, len(pos), 4):
            pos[kk, r.integers(0, 4)] = [np.nan, np.inf, -np.inf, 1e30][r.integers(0, 4)]
            if r.random() < 0.3:
                pos[kk] = [r.uniform(-1, 1), r.uniform(-1, 1), 0.2, np.inf]
        mode = (LINES, LINE_STRIP)[i % 2]
        add("nonfinite", f"{MODE_NAME[mode]} w={1 + i % 3}",
            [(pos, *varyings(r, len(pos)), mode, State(1.0 + i % 3))])
    for i in range(2 if q else 4):                                 # 4c. lines drawn with ctx.wireframe and offset on
        pos = gen_lines(r, n, ("random", "clipped")[i % 2])
        st = State(1.0 + i, LAST if i % 2 else FIRST, offset=(2.0, 1000.0), depth=True, wire=True)
        add("LINES+wire state", f"{('random', 'clipped')[i % 2]} {st.describe()}",
            [(pos, *varyings(r, len(pos)), (LINES, LINE_LOOP)[i % 2], st)])
    # 5. wireframe
    tkinds = ["random", "small", "perspective", "clipped", "degenerate"]
    nt = 6 if q else 14
    for mode in (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN):
        for prov in (LAST, FIRST):
            for cull in ((None, "back") if q else (None, "back", "front")):
                for front in (("ccw",) if q else ("ccw", "cw")):
                    kind = tkinds[(len(out)) % len(tkinds)]
                    if mode == TRIANGLES:
                        pos = gen_triangles(r, nt, kind)
                    elif mode == TRIANGLE_STRIP:
                        pos = gen_strip(r, nt + 1, "clipped" if kind == "clipped" else "random")
                    else:
                        a = np.sort(r.uniform(0, 2 * np.pi, nt + 1)); rad = r.uniform(0.2, 1.6, nt + 1)
                        xy = np.concatenate([[r.uniform(-0.4, 0.4, 2)], np.stack([rad * np.cos(a), rad * np.sin(a)], 1)])
                        w = r.uniform(0.5, 2.5, nt + 2); z = r.uniform(-1.4, 1.4, (nt + 2, 1))
                        pos = (np.concatenate([xy, z, np.ones((nt + 2, 1))], 1) * w[:, None]).astype(F32)
                    st = State(1.0 if len(out) % 3 else 3.0, prov, cull, front, wire=True)
                    add("wireframe", f"{MODE_NAME[mode]} {kind if mode == TRIANGLES else ''} {st.describe()}",
                        [(pos, *varyings(r, len(pos)), mode, st)])
    for off in ([(0.0, 1000.0), (2.0, 0.0)] if q else [(0.0, 1000.0), (0.0, -3e4), (2.0, 0.0), (-1.5, 2.0),
                                                         (4.0, 5e6), (0.0, 5e6)]):
        for kind in ("random", "small", "perspective", "clipped", "degenerate"):   # 6. wireframe + offset, Z24
            pos = gen_triangles(r, nt, kind)
            st = State(1.0, offset=off, depth=True, wire=True)
            add("wire+offset", f"{kind} {st.describe()}", [(pos, *varyings(r, len(pos)), TRIANGLES, st)])
    return out


ABLATIONS = [
    ("snapping: round half to even (the triangle rule) instead of util_iround", {"snap_half_even"}),
    ("width: truncated instead of rounded (int(width))", {"width_trunc"}),
    ("width: not rounded to an integer (round(width * 256))", {"width_exact"}),
    ("major axis: x-major only when |dx| > |dy| (ties y-major)", {"ymajor_ties"}),
    ("no diamond-exit adjustment of the ends", {"no_diamond"}),
    ("y-major end test with xintersect > 0 (as x-major) instead of >= 0", {"ymajor_end_gt"}),
    ("no fill-rule bias on the four edges", {"no_fill_rule"}),
    ("bounding box: the whole framebuffer instead of l.556-564's box", {"bbox_whole_framebuffer"}),
    ("attributes: true gradient da*(dx, dy)/len^2 instead of along the major axis", {"attr_true_slope"}),
    ("attributes: the reference page's dadx = (a1 - a2) / dx (one division)", {"attr_page_formula"}),
    ("attributes: a0 relative to the vertex after the swap", {"a0_after_swap"}),
    ("attributes: plain mul/add per pixel instead of FMA", {"interp_no_fma"}),
    ("flat: provoking vertex taken after the swap", {"flat_after_swap"}),
    ("clipping: noperspective varyings with the clip-space t", {"nopersp_with_t"}),
    ("wireframe: edges 0-1, 1-2, 2-0 instead of 2-0, 0-1, 1-2", {"wire_edge_order_012"}),
    ("wireframe: each edge drawn in the other direction", {"wire_edges_reversed"}),
    ("wireframe: edges along the frustum planes drawn", {"wire_clip_edges"}),
    ("wireframe: zero-area triangles dropped", {"wire_cull_zero"}),
    ("wireframe: gl_FrontFacing always true (as plain lines)", {"wire_facing_true"}),
    ("wireframe: no polygon offset", {"wire_no_offset"}),
    ("wireframe: offset not saturated per vertex", {"wire_offset_unclamped"}),
    ("wireframe: a NaN offset (zero det, factor 0 or Inf) stays NaN instead of SATURATE's 0", {"wire_saturate_keeps_nan"}),
]


def main():
    t0 = time.time()
    seed = int(sys.argv[sys.argv.index("--seed") + 1]) if "--seed" in sys.argv else 2027
    r = np.random.default_rng(seed)
    gl = GL()
    allc = cases(r)
    print(f"llvmpipe: {gl.ctx.info['GL_RENDERER']}, {W}x{H}, {'quick' if QUICK else 'full'} run, {len(allc)} cases")
    print("GL_ALIASED_LINE_WIDTH_RANGE", gl.ctx.info["GL_ALIASED_LINE_WIDTH_RANGE"],
          "GL_SMOOTH_LINE_WIDTH_RANGE", gl.ctx.info["GL_SMOOTH_LINE_WIDTH_RANGE"],
          "granularity", gl.ctx.info["GL_SMOOTH_LINE_WIDTH_GRANULARITY"])
    verbose = "--verbose" in sys.argv
    if verbose:
        print("| group | case | " + " | ".join(KEYS) + " |"); print("|---" * (len(KEYS) + 2) + "|")
    totals, refs, nbad = {}, [], 0
    for group, name, draws in allc:
        ref = gl.run(draws)
        refs.append(ref)
        depth = any(d[5].depth for d in draws)
        res = compare(ref, model_run(draws), depth)
        tot = totals.setdefault(group, {k: 0 for k in KEYS + ["configs"]})
        tot["configs"] += 1
        for k in KEYS:
            tot[k] += res[k]
        bad = any(res[k] for k in KEYS if k != "pixels")
        nbad += bad
        if verbose or bad:
            print(f"| {group} | {name} | " + " | ".join(str(res[k]) for k in KEYS) + " |" + (" MISMATCH" if bad else ""))
    print("\nAgreement (mismatching pixels; 'pixels' = pixels covered in the end, 'count' = pixels whose number of "
          "fragments differs)")
    print("| group | configs | " + " | ".join(KEYS) + " |"); print("|---" * (len(KEYS) + 2) + "|")
    for g, tot in totals.items():
        print(f"| {g} | {tot['configs']} | " + " | ".join(str(tot[k]) for k in KEYS) + " |")
    if "--no-ablations" not in sys.argv:
        print("\nAblations (same data; mismatching pixels summed over all cases)")
        print("| ablation | count | coverage | z | w | smooth | nopersp | flat | facing | z24 |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        global RULE
        for label, rule in ABLATIONS:
            RULE = rule
            acc = {k: 0 for k in KEYS}
            for (group, name, draws), ref in zip(allc, refs):
                depth = any(d[5].depth for d in draws)
                res = compare(ref, model_run(draws), depth)
                for k in KEYS:
                    acc[k] += res[k]
            RULE = set()
            print(f"| {label} | " + " | ".join(str(acc[k]) for k in
                                              ("count", "coverage", "z", "w", "smooth", "nopersp", "flat", "facing", "z24")) + " |")
    print(f"\n{time.time() - t0:.1f} s; {nbad} of {len(allc)} cases mismatch")
    return 1 if nbad else 0


if __name__ == "__main__":
    sys.exit(main())
