"""Model of Mesa 22.3.6 llvmpipe's polygon offset, provoking vertex and depth clamp / depth range (as
moderngl sets them: ctx.polygon_offset, ctx.provoking_vertex, ctx.depth_clamp_range), checked bit-exactly
against llvmpipe.

Standalone: numpy + moderngl only. Every case draws random triangles (small, steep, coplanar pairs, near
the depth range's ends, crossing the clip planes) into an RGBA32F target that receives
(gl_FragCoord.z, flat float, float(flat int), gl_FrontFacing ? 1 : -1) and a Z24 depth buffer
(GL_DEPTH_COMPONENT24 renderbuffer, or a depth texture read back through texelFetch), with the depth test
on, and compares every pixel with the model below. Then the ablations: plausible wrong rules, same data.

    python depth_state.py            # full run (about a minute and a half here)
    python depth_state.py --quick    # fewer triangles / configurations

Sources (mesa-22.3.6-1+deb12u1): src/gallium/drivers/llvmpipe/lp_state_setup.c (lp_do_offset_tri,
init_args, emit_tri_coef, lp_make_setup_variant_key), lp_bld_interp.c (the offset added to z),
lp_state_fs.c (lp_build_depth_clamp), lp_setup.c (viewport min/max depth), lp_setup_tri.c
(triangle_both), lp_setup_vbuf.c (strip/fan vertex order), src/gallium/auxiliary/draw/draw_pipe_clip.c,
src/mesa/main/viewport.c, src/mesa/state_tracker/st_atom_rasterizer.c. See notes/llvmpipe-depth-state.md.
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
warnings.simplefilter("ignore", RuntimeWarning)
W, H = (64, 48) if QUICK else (96, 72)
TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 0x0004, 0x0005, 0x0006
FIRST, LAST = 0x8E4D, 0x8E4E
MODE_NAME = {TRIANGLES: "TRIANGLES", TRIANGLE_STRIP: "STRIP", TRIANGLE_FAN: "FAN"}
BACKGROUND = F32(-7.0)


def f32(x):
    return F32(x)


def fma(a, b, c):
    """float32 fused multiply-add through float64 (the product of two float32 is exact in float64)."""
    return (np.asarray(a, F64) * np.asarray(b, F64) + np.asarray(c, F64)).astype(F32)


def minps(a, b):  # x86 minps: a < b ? a : b (NaN -> b)
    return np.where(a < b, a, b).astype(F32)


def maxps(a, b):  # x86 maxps: a > b ? a : b (NaN -> b)
    return np.where(a > b, a, b).astype(F32)


# --------------------------------------------------------------------------
# state as llvmpipe sees it
# --------------------------------------------------------------------------
class State:
    """The moderngl settings, translated as Mesa does."""

    def __init__(self, offset=(0.0, 0.0), provoking=LAST, clamp_range=None, cull=None, rule=()):
        self.factor, self.units = F32(offset[0]), F32(offset[1])   # moderngl casts both to float
        self.provoking, self.cull, self.rule = provoking, cull, set(rule)
        # GL_POLYGON_OFFSET_FILL is enabled iff factor or units is non-zero (moderngl.cpp set_polygon_offset);
        # st_atom_rasterizer.c copies units/scale only then; llvmpipe keys the offset on scale or units != 0.
        self.offset_on = bool(self.factor != 0 or self.units != 0)
        mrd = 1.0 / ((1 << 24) - 1)                                 # util_get_depth_format_mrd, double
        two = 1.0 if "units_no_x2" in self.rule else 2.0
        self.units_key = F32(F64(self.units) * mrd * two)           # lp_make_setup_variant_key
        # depth range: glDepthRange(double) -> SATURATE -> stored as GLfloat (main/viewport.c)
        n, f = (0.0, 1.0) if clamp_range is None else clamp_range
        n, f = F32(min(max(n, 0.0), 1.0)), F32(min(max(f, 0.0), 1.0))
        self.clamp = clamp_range is not None                        # GL_DEPTH_CLAMP on with a range
        self.sz = F32(0.5 * (F64(f) - F64(n)))                     # _mesa_get_viewport_xform, double
        self.tz = F32(0.5 * (F64(n) + F64(f)))
        a, b = F32(self.tz - self.sz), F32(self.tz + self.sz)       # util_viewport_zmin_zmax, float32
        self.zmin, self.zmax = (a, b) if a < b else (b, a)
        if "clamp_to_nf" in self.rule:
            self.zmin, self.zmax = min(n, f), max(n, f)
        self.n, self.f = n, f


# --------------------------------------------------------------------------
# primitive assembly: the vertex order llvmpipe gives each triangle (lp_setup_vbuf.c,
# draw_decompose_tmp.h); the provoking vertex is v0 (first) or v2 (last) of it.
# --------------------------------------------------------------------------
def triangle_order(mode, count, provoking):
    k = np.arange(count // 3 if mode == TRIANGLES else max(count - 2, 0))
    if mode == TRIANGLES:
        return np.stack([3 * k, 3 * k + 1, 3 * k + 2], 1)
    odd = k & 1
    if mode == TRIANGLE_STRIP:
        if provoking == FIRST:
            return np.stack([k, k + 1 + odd, k + 2 - odd], 1)
        return np.stack([k + odd, k + 1 - odd, k + 2], 1)
    if provoking == FIRST:
        return np.stack([k + 1, k + 2, np.zeros_like(k)], 1)
    return np.stack([np.zeros_like(k), k + 1, k + 2], 1)


# --------------------------------------------------------------------------
# clipping (draw_pipe_clip.c), with the window transform of new vertices in C
# --------------------------------------------------------------------------
PLANES = np.array([[-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [0, 0, -1, 1]], F32)


def outcode(p, st):
    x, y, z, w = p
    m = (not x <= w) | (not x + w >= 0) << 1 | (not y <= w) << 2 | (not y + w >= 0) << 3
    if not st.clamp or "clip_z_with_clamp" in st.rule:           # draw_update_clip_flags: clip_z off
        m |= (not z + w >= 0) << 4 | (not z <= w) << 5
    return int(m)


def dot4(v, p):
    s = f32(v[0] * p[0]); s = f32(s + f32(v[1] * p[1])); s = f32(s + f32(v[2] * p[2]))
    return f32(s + f32(v[3] * p[3]))


def window_jit(p, st):
    x, y, z, w = p
    oow = f32(f32(1) / w)
    return (fma(f32(x * oow), f32(W / 2), f32(W / 2)), fma(f32(y * oow), f32(H / 2), f32(H / 2)),
            fma(f32(z * oow), st.sz, st.tz), oow)


def window_c(p, st):
    x, y, z, w = p
    oow = f32(f32(1) / w)
    return (f32(f32(f32(x * oow) * f32(W / 2)) + f32(W / 2)), f32(f32(f32(y * oow) * f32(H / 2)) + f32(H / 2)),
            f32(f32(f32(z * oow) * st.sz) + st.tz), oow)


def lerp(t, a, b):
    return tuple(f32(a[c] + f32(t * f32(b[c] - a[c]))) for c in range(4))


def clip_triangle(tri, st):
    """tri: 3 clip positions in emitted order. Returns a list of triangles of window positions (emitted
    order for setup) -- the flat value always comes from the original provoking vertex."""
    codes = [outcode(p, st) for p in tri]
    if not (codes[0] | codes[1] | codes[2]):
        return [[window_jit(p, st) for p in tri]]
    if codes[0] & codes[1] & codes[2]:
        return []
    mask = codes[0] | codes[1] | codes[2]
    poly = [(tuple(F32(c) for c in p), False) for p in tri]
    for pi in range(6):
        if not mask & (1 << pi) or len(poly) < 3:
            continue
        out, n = [], len(poly)
        prev = poly[0]; dprev = dot4(prev[0], PLANES[pi])
        if not np.isfinite(dprev):
            return []
        for i in range(1, n + 1):
            cur = poly[i % n]; d = dot4(cur[0], PLANES[pi])
            if not np.isfinite(d):
                return []
            if dprev >= 0:
                out.append(prev); diff = d < 0
            else:
                diff = not d < 0
            if diff:
                denom = f32(d - dprev)
                if d < 0:
                    nv = lerp(f32(d / denom), cur[0], prev[0]) if -d < dprev else lerp(f32(-dprev / denom), prev[0], cur[0])
                else:
                    nv = lerp(f32(-dprev / denom), prev[0], cur[0]) if -dprev < d else lerp(f32(d / denom), cur[0], prev[0])
                out.append((nv, True))
            prev, dprev = cur, d
        poly = out
    if len(poly) < 3:
        return []
    win = [window_c(p, st) if new else window_jit(p, st) for p, new in poly]
    if st.provoking == FIRST:                                 # emit_poly
        return [[win[0], win[i - 1], win[i]] for i in range(2, len(win))]
    return [[win[i - 1], win[i], win[0]] for i in range(2, len(win))]


# --------------------------------------------------------------------------
# setup, offset, interpolation, depth
# --------------------------------------------------------------------------
def polygon_offset(v, st):
    """lp_do_offset_tri on the (re-ordered) setup vertices, every step a float32 operation."""
    (x0, y0, z0, _), (x1, y1, z1, _), (x2, y2, z2, _) = v
    dx01, dy01, dz01 = f32(x0 - x1), f32(y0 - y1), f32(z0 - z1)
    dx20, dy20, dz20 = f32(x2 - x0), f32(y2 - y0), f32(z2 - z0)
    ooa = f32(f32(1) / f32(f32(dx01 * dy20) - f32(dy01 * dx20)))
    res1 = f32(f32(dz20 * dy01) - f32(dy20 * dz01))
    res2 = f32(f32(dx20 * dz01) - f32(dz20 * dx01))
    dzdx, dzdy = abs(f32(res1 * ooa)), abs(f32(res2 * ooa))
    mx = dzdx if (dzdx > dzdy or np.isnan(dzdx) or np.isnan(dzdy)) else dzdy   # fcmp ugt + select
    return f32(st.units_key + f32(mx * st.factor))


def raster(v, flat, st, zbuf, cbuf):
    """One triangle (3 window positions in emitted order) into the Z24 buffer and the RGBA32F image."""
    X = [np.rint(f32(f32(p[0] - f32(0.5)) * f32(256))) for p in v]
    Y = [np.rint(f32(f32(p[1] - f32(0.5)) * f32(256))) for p in v]
    if not all(np.isfinite(X + Y)):
        return
    X = [int(a) for a in X]; Y = [int(a) for a in Y]
    area = (X[0] - X[1]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[0] - Y[1])
    if area == 0:
        return
    front = area < 0                         # FBO, GL_CCW front: a GL-CCW triangle has negative area here
    if st.cull == "back" and not front or st.cull == "front" and front:
        return
    if area < 0:
        order = [0, 2, 1] if (st.provoking == FIRST and "reorder_as_last" not in st.rule) else [1, 0, 2]
        v = [v[i] for i in order]; X = [X[i] for i in order]; Y = [Y[i] for i in order]
    px0 = max(0, min(X) >> 8); px1 = min(W - 1, (max(X) - 1) >> 8)
    py0 = max(0, min(Y) >> 8); py1 = min(H - 1, (max(Y) - 1) >> 8)
    if px0 > px1 or py0 > py1:
        return
    py, px = np.mgrid[py0:py1 + 1, px0:px1 + 1]
    inside = np.ones(px.shape, bool)
    for i in range(3):
        j = (i + 1) % 3
        dcdx, dcdy = Y[i] - Y[j], X[i] - X[j]
        c = dcdx * X[i] - dcdy * Y[i] + (1 if dcdx < 0 or (dcdx == 0 and dcdy > 0) else 0)
        inside &= (c - dcdx * 256 * px.astype(np.int64) + dcdy * 256 * py.astype(np.int64)) > 0
    if not inside.any():
        return
    px, py = px[inside], py[inside]
    # z plane from the unsnapped float32 window positions (lp_state_setup.c calc_coef4)
    (X0, Y0, Z0, _), (X1, Y1, Z1, _), (X2, Y2, Z2, _) = v
    dx01, dy01, dx20, dy20 = f32(X0 - X1), f32(Y0 - Y1), f32(X2 - X0), f32(Y2 - Y0)
    ooa = f32(f32(1) / f32(f32(dx01 * dy20) - f32(dy01 * dx20)))
    dx20o, dy20o, dx01o, dy01o = f32(dx20 * ooa), f32(dy20 * ooa), f32(dx01 * ooa), f32(dy01 * ooa)
    da01, da20 = f32(Z0 - Z1), f32(Z2 - Z0)
    dzdx = f32(f32(da01 * dy20o) - f32(da20 * dy01o)); dzdy = f32(f32(da20 * dx01o) - f32(da01 * dx20o))
    z0p = f32(Z0 - f32(f32(dzdx * f32(X0 - f32(0.5))) + f32(dzdy * f32(Y0 - f32(0.5)))))
    if st.offset_on and "offset_per_vertex" in st.rule:    # as draw_pipe_offset.c does (without SATURATE)
        off = polygon_offset(v, st)
        v = [(p[0], p[1], f32(p[2] + off), p[3]) for p in v]
        st = State(rule=st.rule | {"__no_offset"}, clamp_range=None if not st.clamp else (st.n, st.f),
                   provoking=st.provoking, cull=st.cull)
        (X0, Y0, Z0, _), (X1, Y1, Z1, _), (X2, Y2, Z2, _) = v
        da01, da20 = f32(Z0 - Z1), f32(Z2 - Z0)
        dzdx = f32(f32(da01 * dy20o) - f32(da20 * dy01o)); dzdy = f32(f32(da20 * dx01o) - f32(da01 * dx20o))
        z0p = f32(Z0 - f32(f32(dzdx * f32(X0 - f32(0.5))) + f32(dzdy * f32(Y0 - f32(0.5)))))
    z = fma(dzdy, py.astype(F32), fma(dzdx, px.astype(F32), z0p))
    if st.offset_on:
        if "offset_from_plane" in st.rule:
            mx = max(abs(dzdx), abs(dzdy)); off = f32(st.units_key + f32(mx * st.factor))
        else:
            off = polygon_offset(v, st)
        if "offset_after_z24" not in st.rule:
            z = (z + off).astype(F32)
    fragz = z
    zc = maxps(minps(z, F32(1)), F32(0))                   # restrict_depth_values (lp_build_clamp)
    if st.clamp and "no_depth_clamp" not in st.rule:
        zc = maxps(minps(zc, st.zmax), st.zmin)            # lp_build_depth_clamp
    if "clamp_fragcoord" in st.rule:
        fragz = zc
    z24 = np.rint((zc * F32(16777215)).astype(F32)).astype(np.int64)
    if st.offset_on and "offset_after_z24" in st.rule:
        z24 = np.clip(z24 + int(np.rint(float(polygon_offset(v, st)) * 16777215)), 0, 16777215)
    for k in range(len(px)):                              # depth test LESS, in draw order
        if z24[k] < zbuf[py[k], px[k]]:
            zbuf[py[k], px[k]] = z24[k]
            cbuf[py[k], px[k]] = (fragz[k], flat[0], F32(flat[1]), F32(1 if front else -1))


def model_draw(pos, flat_f, flat_i, mode, st, zbuf, cbuf):
    """pos (V, 4) float32 clip positions; flat_f (V,), flat_i (V,) per-vertex flat values."""
    prov = 0 if st.provoking == FIRST else 2
    geo = st
    if "order_as_last" in st.rule and st.provoking == FIRST:
        geo = State(provoking=LAST, clamp_range=None if not st.clamp else (st.n, st.f), cull=st.cull, rule=st.rule)
        geo.factor, geo.units, geo.units_key, geo.offset_on = st.factor, st.units, st.units_key, st.offset_on
    for tri in triangle_order(mode, len(pos), geo.provoking):
        if "flat_always_last" in st.rule:
            pv = tri[2]
        elif geo is not st:    # GL's first vertex of the triangle: k (strip), k+1 (fan), 3k (list)
            pv = {TRIANGLES: tri[0], TRIANGLE_STRIP: min(tri[0], tri[1]), TRIANGLE_FAN: tri[1]}[mode]
        else:
            pv = tri[prov]
        flat = (flat_f[pv], flat_i[pv])
        for t in clip_triangle([tuple(pos[i]) for i in tri], geo):
            raster(t, flat, geo, zbuf, cbuf)


# --------------------------------------------------------------------------
# llvmpipe
# --------------------------------------------------------------------------
VS = """#version 330
in vec4 in_pos; in float in_ff; in int in_fi;
flat out float v_ff; flat out int v_fi;
void main() { gl_Position = in_pos; v_ff = in_ff; v_fi = in_fi; }"""
FS = """#version 330
flat in float v_ff; flat in int v_fi; out vec4 o;
void main() { o = vec4(gl_FragCoord.z, v_ff, float(v_fi), gl_FrontFacing ? 1.0 : -1.0); }"""
VS_QUAD = """#version 330
in vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }"""
FS_FETCH = """#version 330
uniform sampler2D d; out vec4 o;
void main() { o = texelFetch(d, ivec2(gl_FragCoord.xy), 0); }"""


class GL:
    def __init__(self):
        self.ctx = ctx = moderngl.create_standalone_context(backend="egl", require=330)
        self.prog = ctx.program(vertex_shader=VS, fragment_shader=FS)
        self.fetch = ctx.program(vertex_shader=VS_QUAD, fragment_shader=FS_FETCH)
        quad = np.array([-1, -1, 3, -1, -1, 3], "f4")
        self.quad = ctx.vertex_array(self.fetch, [(ctx.buffer(quad.tobytes()), "2f", "p")])
        self.col = ctx.texture((W, H), 4, dtype="f4")
        self.rb = ctx.depth_renderbuffer((W, H))
        self.dt = ctx.depth_texture((W, H))
        self.dt.compare_func = ""
        self.dt.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.fbo_rb = ctx.framebuffer([self.col], self.rb)
        self.fbo_dt = ctx.framebuffer([self.col], self.dt)
        self.fetch_out = ctx.texture((W, H), 4, dtype="f4")
        self.fbo_fetch = ctx.framebuffer([self.fetch_out])

    def run(self, draws, depth_texture=False, depth_func="<"):
        """draws: list of (pos, flat_f, flat_i, mode, State). Returns colour (H, W, 4), depth float (H, W)
        from fbo.read, and for a depth texture the texelFetch'd value (else None)."""
        ctx = self.ctx
        fbo = self.fbo_dt if depth_texture else self.fbo_rb
        fbo.use()
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = depth_func
        fbo.clear(BACKGROUND, BACKGROUND, BACKGROUND, BACKGROUND, depth=1.0)
        for pos, ff, fi, mode, st in draws:
            ctx.polygon_offset = (float(st.factor), float(st.units))
            ctx.provoking_vertex = st.provoking
            ctx.depth_clamp_range = None if not st.clamp else (float(st.n), float(st.f))
            if st.cull:
                ctx.enable(moderngl.CULL_FACE); ctx.cull_face = st.cull
            else:
                ctx.disable(moderngl.CULL_FACE)
            data = np.zeros(len(pos), [("p", "f4", 4), ("f", "f4"), ("i", "i4")])
            data["p"], data["f"], data["i"] = pos, ff, fi
            vao = ctx.vertex_array(self.prog, [(ctx.buffer(data.tobytes()), "4f 1f 1i", "in_pos", "in_ff", "in_fi")])
            vao.render(mode)
            vao.release()
        ctx.polygon_offset = (0.0, 0.0); ctx.provoking_vertex = LAST; ctx.depth_clamp_range = None
        ctx.disable(moderngl.CULL_FACE)
        col = np.frombuffer(fbo.read(components=4, dtype="f4"), F32).reshape(H, W, 4)
        dep = np.frombuffer(fbo.read(attachment=-1, components=1, dtype="f4"), F32).reshape(H, W)
        fetched = None
        if depth_texture:
            ctx.disable(moderngl.DEPTH_TEST)
            self.fbo_fetch.use(); self.dt.use(0); self.fetch["d"] = 0
            self.quad.render(moderngl.TRIANGLES)
            fetched = np.frombuffer(self.fbo_fetch.read(components=4, dtype="f4"), F32).reshape(H, W, 4)[..., 0]
        return col, dep, fetched


def z24_to_read_float(z24):
    """What fbo.read(attachment=-1, dtype='f4') returns for a Z24 value (u_format_zs.c, in double)."""
    return (z24.astype(F64) * (1.0 / 0xFFFFFF)).astype(F32)


def model_run(draws, rule=()):
    zbuf = np.full((H, W), 0xFFFFFF, np.int64)
    cbuf = np.full((H, W, 4), BACKGROUND, F32)
    for pos, ff, fi, mode, st in draws:
        if rule:
            st = State((st.factor, st.units), st.provoking, None if not st.clamp else (st.n, st.f), st.cull, rule)
        model_draw(pos, ff, fi, mode, st, zbuf, cbuf)
    return cbuf, zbuf


def same(a, b):
    return (a == b) | (np.isnan(a) & np.isnan(b))


def compare(ref, mod):
    col, dep, fetched = ref
    cbuf, zbuf = mod
    covered_ref = col[..., 3] != BACKGROUND
    covered_mod = cbuf[..., 3] != BACKGROUND
    both = covered_ref & covered_mod
    r = {"pixels": int((covered_ref | covered_mod).sum()),
         "coverage": int((covered_ref != covered_mod).sum()),
         "z24": int((~same(dep, z24_to_read_float(zbuf))).sum()),
         "fragz": int((both & ~same(col[..., 0], cbuf[..., 0])).sum()),
         "flat": int((both & ~(same(col[..., 1], cbuf[..., 1]) & same(col[..., 2], cbuf[..., 2]))).sum()),
         "facing": int((both & (col[..., 3] != cbuf[..., 3])).sum())}
    if fetched is not None:
        r["fetch"] = int((~same(fetched, (zbuf.astype(F32) * F32(1.0 / 16777215))
                                .astype(F32))).sum())
        r["fetch_ref"] = fetched
    return r


# --------------------------------------------------------------------------
# triangle generators (clip positions)
# --------------------------------------------------------------------------
def gen_triangles(r, n, kind, zlo=-1.0, zhi=1.0):
    """(3n, 4) clip positions."""
    if kind == "random":
        ndc = np.concatenate([r.uniform(-1, 1, (n, 3, 2)), r.uniform(zlo, zhi, (n, 3, 1))], -1)
        w = np.ones((n, 3, 1))
    elif kind == "small":
        c = r.uniform(-0.9, 0.9, (n, 1, 2)); s = r.uniform(0.02, 0.15, (n, 1, 1))
        ndc = np.concatenate([c + s * r.uniform(-1, 1, (n, 3, 2)), r.uniform(zlo, zhi, (n, 3, 1))], -1)
        w = np.ones((n, 3, 1))
    elif kind == "steep":   # a few pixels across, z from one end of the range to the other
        c = r.uniform(-0.8, 0.8, (n, 1, 2)); s = r.uniform(0.03, 0.3, (n, 1, 1))
        z = np.stack([np.full(n, zlo), np.full(n, zhi), r.uniform(zlo, zhi, n)], 1)[..., None]
        ndc = np.concatenate([c + s * r.uniform(-1, 1, (n, 3, 2)), z], -1)
        w = np.ones((n, 3, 1))
    elif kind == "perspective":
        ndc = np.concatenate([r.uniform(-0.95, 0.95, (n, 3, 2)), r.uniform(zlo, zhi, (n, 3, 1))], -1)
        w = r.uniform(0.3, 4.0, (n, 3, 1))
    elif kind == "clipped":  # crossing x/y and the near/far planes
        ndc = np.concatenate([r.uniform(-2.5, 2.5, (n, 3, 2)), r.uniform(-1.8, 1.8, (n, 3, 1))], -1)
        w = r.uniform(0.5, 3.0, (n, 3, 1))
    else:
        raise ValueError(kind)
    return np.concatenate([ndc * w, w], -1).reshape(-1, 4).astype(F32)


def flats(r, v):
    return r.uniform(-100, 100, v).astype(F32), r.integers(-1000000, 1000000, v).astype(np.int32)


# --------------------------------------------------------------------------
# the cases
# --------------------------------------------------------------------------
OFFSETS = [(1.0, 1.0), (-1.0, -1.0), (2.5, 0.0), (0.0, 3.0), (0.0, -3.0), (1.5, -2.0), (-0.75, 4.0),
           (100.0, 0.0), (0.0, 20000.0), (0.0, 1e6), (-4.0, -1.0), (0.3333, 0.1)]
# (0.5118, 0.9505) and (0.8277, 0.4092): translate -/+ scale is not n, f in float32 and rounds to another Z24
RANGES = [(0.0, 1.0), (0.25, 0.75), (0.5118, 0.9505), (0.9, 0.1), (0.5, 0.5), (0.0, 0.0), (1.0, 1.0),
          (0.8277, 0.4092), (0.1, 0.3), (0.3333333, 0.6666667), (-0.5, 1.5), (0.2, 0.2000001)]


def cases(r):
    nt = 10 if QUICK else 40
    out = []
    # 1. polygon offset: a draw without offset, then the same triangles with it (coplanar pairs), plus
    #    small, steep, perspective, near-the-ends and clipped triangles
    offs = OFFSETS[:6] if QUICK else OFFSETS + [tuple(r.uniform(-5, 5, 2)) for _ in range(4)]
    for i, off in enumerate(offs):
        kind = ["random", "small", "steep", "perspective", "clipped"][i % 5]
        zlo, zhi = (-1.0, 1.0) if i % 3 else (0.9, 1.0) if i % 2 else (-1.0, -0.9)
        pos = gen_triangles(r, nt, kind, zlo, zhi); ff, fi = flats(r, len(pos))
        dt = bool(i % 2)
        out.append((f"offset {off} {kind} z[{zlo},{zhi}]" + (" depth-texture" if dt else ""),
                    [(pos, ff, fi, TRIANGLES, State()), (pos, ff + 1, fi + 1, TRIANGLES, State(off))], dt))
    # 2. provoking vertex: modes x conventions x culling, with clipping and perspective
    for mode in (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN):
        for prov in (FIRST, LAST):
            for cull in ((None, "back") if QUICK else (None, "back", "front")):
                nv = 3 * nt if mode == TRIANGLES else nt + 2
                if mode == TRIANGLE_FAN:   # a fan around a centre, radius through the clip planes
                    a = np.sort(r.uniform(0, 2 * np.pi, nv - 1)); rad = r.uniform(0.3, 1.8, nv - 1)
                    w = r.uniform(0.5, 2.5, nv)
                    xy = np.concatenate([[r.uniform(-0.5, 0.5, 2)], np.stack([rad * np.cos(a), rad * np.sin(a)], 1)])
                    z = r.uniform(-1.6, 1.6, (nv, 1))
                    pos = (np.concatenate([xy, z, np.ones((nv, 1))], 1) * w[:, None]).astype(F32)
                elif mode == TRIANGLE_STRIP:
                    x = np.linspace(-1.4, 1.4, nv) + r.uniform(-0.1, 0.1, nv)
                    sign = {"back": -1, "front": 1}.get(cull, r.choice([-1, 1]))   # keep what is not culled
                    y = sign * np.where(np.arange(nv) % 2, 0.6, -0.6) + r.uniform(-0.8, 0.8, nv)
                    w = r.uniform(0.5, 2.5, nv); z = r.uniform(-1.6, 1.6, nv)
                    pos = (np.stack([x, y, z, np.ones(nv)], 1) * w[:, None]).astype(F32)
                else:
                    pos = np.concatenate([gen_triangles(r, nt // 2, "clipped"),
                                          gen_triangles(r, nt - nt // 2, "perspective")])
                ff, fi = flats(r, len(pos))
                out.append((f"provoking {'FIRST' if prov == FIRST else 'LAST '} {MODE_NAME[mode]} cull={cull}",
                            [(pos, ff, fi, mode, State(provoking=prov, cull=cull))], False))
    # 3. depth clamp + depth range: near/far clipping off, z clamped
    rngs = RANGES[:5] if QUICK else RANGES + [tuple(round(float(v), 6) for v in np.sort(r.uniform(0, 1, 2))[::(1 if k % 2 else -1)])
                                              for k in range(4)]
    for i, rg in enumerate(rngs):
        kind = ["clipped", "perspective", "steep", "random"][i % 4]
        pos = gen_triangles(r, nt, kind, -1.6, 1.6); ff, fi = flats(r, len(pos))
        dt = bool(i % 2)
        out.append((f"depth_clamp_range {rg} {kind}" + (" depth-texture" if dt else ""),
                    [(pos, ff, fi, TRIANGLES, State(clamp_range=rg))], dt))
    # 4. all three together
    for i in range(2 if QUICK else 6):
        mode = [TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN][i % 3]
        pos = gen_triangles(r, nt, "clipped", -1.6, 1.6)[: (3 * nt if mode == TRIANGLES else nt + 2)]
        ff, fi = flats(r, len(pos))
        st = State(OFFSETS[i % len(OFFSETS)], FIRST if i % 2 else LAST, RANGES[(i + 1) % len(RANGES)],
                   "back" if i % 3 == 0 else None)
        out.append((f"combined {MODE_NAME[mode]} offset {OFFSETS[i % len(OFFSETS)]} range "
                    f"{RANGES[(i + 1) % len(RANGES)]} {'FIRST' if i % 2 else 'LAST'}",
                    [(pos, ff, fi, mode, State()), (pos, ff, fi, mode, st)], bool(i % 2)))
    return out


ABLATIONS = {
    "offset": [("units = units*mrd (no x2)", ("units_no_x2",)),
               ("max |dz/dx|,|dz/dy| from the z plane's dadx/dady", ("offset_from_plane",)),
               ("offset added after the Z24 conversion (integer units)", ("offset_after_z24",)),
               ("offset added to the vertices' window z before setup (draw stage style)", ("offset_per_vertex",))],
    "provoking": [("flat value always from the last vertex", ("flat_always_last",)),
                  ("FIRST: negative area re-ordered as for LAST (v1,v0,v2)", ("reorder_as_last",)),
                  ("FIRST: LAST's vertex order, clipping and re-ordering; only the flat vertex changed",
                   ("order_as_last",))],
    "depth_clamp": [("no clamp to the depth range (only [0,1])", ("no_depth_clamp",)),
                    ("clamp to [min(n,f), max(n,f)] instead of translate -/+ scale", ("clamp_to_nf",)),
                    ("near/far clipping still on", ("clip_z_with_clamp",)),
                    ("gl_FragCoord.z clamped like the depth", ("clamp_fragcoord",))],
}


def wireframe_check(gl):
    """ctx.wireframe (glPolygonMode LINE) sends triangles through the draw module's offset stage
    (draw_pipe_offset.c): the offset is added to each vertex's window z and SATURATEd there, before the
    lines are set up. With a constant-z triangle the line z is exact, so every fragment's gl_FragCoord.z
    must be float32(saturate(z + offset)); a filled triangle keeps z + offset unclamped in gl_FragCoord.z."""
    ctx = gl.ctx
    pos = np.array([[-0.8, -0.7, 0.0, 1.0], [0.7, -0.6, 0.0, 1.0], [0.1, 0.8, 0.0, 1.0]], F32)
    rows = []
    for wire in (True, False):
        for units in (1000.0, -1000.0, 5e6, -5e6, 0.0):
            st = State((3.0, units) if units == 0.0 else (0.0, units))
            ctx.wireframe = wire
            col, _, _ = gl.run([(pos, np.zeros(3, F32), np.zeros(3, np.int32), TRIANGLES, st)], depth_func="<=")
            ctx.wireframe = False
            z = col[..., 0][col[..., 3] != BACKGROUND]
            expect = F32(F32(0.5) + st.units_key)
            if wire:
                expect = F32(min(max(expect, F32(0)), F32(1)))
            rows.append((("wireframe" if wire else "filled"), (float(st.factor), float(st.units)), len(z),
                         sorted(set(z.tolist()))[:3], float(expect), int((z != expect).sum())))
    return rows


def main():
    t0 = time.time()
    r = np.random.default_rng(2026)
    gl = GL()
    allc = cases(r)
    print(f"llvmpipe: {gl.ctx.info['GL_RENDERER']}, {W}x{H}, {'quick' if QUICK else 'full'} run")
    keys = ["pixels", "coverage", "z24", "fragz", "flat", "facing", "fetch"]
    print("| case | " + " | ".join(keys) + " |"); print("|---" * (len(keys) + 1) + "|")
    totals = {}
    refs = []
    fetch_rules = {"float32(z24) * float32(1/0xffffff)": 0, "z24 read float (double)": 0,
                   "float32(z24) / 16777215f": 0}
    for name, draws, dt in allc:
        ref = gl.run(draws, dt)
        refs.append(ref)
        res = compare(ref, model_run(draws))
        group = name.split()[0]
        tot = totals.setdefault(group, {k: 0 for k in keys})
        for k in keys:
            tot[k] += res.get(k, 0)
        print(f"| {name} | " + " | ".join(str(res.get(k, "-")) for k in keys) + " |")
        if dt:
            zb = model_run(draws)[1]
            fr = res["fetch_ref"]
            fetch_rules["float32(z24) * float32(1/0xffffff)"] += int((~same(fr, zb.astype(F32) * F32(1.0 / 16777215))).sum())
            fetch_rules["z24 read float (double)"] += int((~same(fr, z24_to_read_float(zb))).sum())
            fetch_rules["float32(z24) / 16777215f"] += int((~same(fr, zb.astype(F32) / F32(16777215))).sum())
    print("\nTotals")
    print("| group | " + " | ".join(keys) + " |"); print("|---" * (len(keys) + 1) + "|")
    for g, tot in totals.items():
        print(f"| {g} | " + " | ".join(str(tot[k]) for k in keys) + " |")
    print("\ntexelFetch of the depth texture (all depth-texture cases, every pixel):")
    for k, v in fetch_rules.items():
        print(f"  {k}: {v} mismatches")
    print("\nAblations (mismatching pixels in z24 / gl_FragCoord.z / flat / coverage, over that group's cases)")
    print("| ablation | z24 | fragz | flat | coverage | pixels |"); print("|---|---|---|---|---|---|")
    groups = {"offset": "offset", "provoking": "provoking", "depth_clamp": "depth_clamp_range"}
    for g, abls in ABLATIONS.items():
        for label, rule in abls:
            acc = {k: 0 for k in keys}
            for (name, draws, dt), ref in zip(allc, refs):
                if name.split()[0] != groups[g] and not (name.startswith("combined")):
                    continue
                res = compare(ref, model_run(draws, rule))
                for k in keys:
                    acc[k] += res.get(k, 0)
            print(f"| {g}: {label} | {acc['z24']} | {acc['fragz']} | {acc['flat']} | {acc['coverage']} | {acc['pixels']} |")
    print("\nDraw-module offset stage (ctx.wireframe) vs setup offset (filled), constant-z triangle at z_win 0.5:")
    print("| mode | (factor, units) | fragments | gl_FragCoord.z values | expected | mismatches |")
    print("|---|---|---|---|---|---|")
    for row in wireframe_check(gl):
        print("| " + " | ".join(str(c) for c in row) + " |")
    print(f"\n{time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
