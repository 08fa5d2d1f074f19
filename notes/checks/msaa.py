"""Model of Mesa 22.3.6 llvmpipe's 4x multisampling (as moderngl drives it), checked bit-exactly against
llvmpipe: per-sample coverage, per-sample depth, shading once per pixel, per-sample colour writes and
blending, clears, GL_MULTISAMPLE off, the scissor, and the resolve done by ctx.copy_framebuffer
(glBlitFramebuffer) into 1x RGBA8, RGBA32F and Z24 targets.

Standalone: numpy + moderngl only. Every case draws random triangles (large, small, thin, sub-pixel,
vertices on the 1/8-pixel grid through the sample points, a shared-edge mesh, perspective, beyond the
framebuffer edge) into a 4x framebuffer of

    attachment 0: RGBA8 multisample texture    <- v_col (smooth, perspective-correct varying)
    attachment 1: RGBA32F multisample texture  <- (x + 1024 y, z, w) of gl_FragCoord, flat triangle id
    depth:        Z24 multisample depth texture (or a multisample depth renderbuffer)

reads every sample back with texelFetch(sampler2DMS, p, s) in a second pass into a 1x RGBA32F target,
resolves with ctx.copy_framebuffer into a 1x framebuffer (RGBA8 + RGBA32F + Z24) and compares every
sample and every resolved pixel with the model below. Then the ablations: plausible wrong rules, same data.

    python msaa.py            # full run
    python msaa.py --quick    # fewer triangles / configurations (64x48, one tile)
    python msaa.py --seeds 5  # the full case list for 5 random seeds (ablations on the first only)

Sources (mesa-22.3.6-1+deb12u1, src/gallium/): drivers/llvmpipe/lp_setup_tri.c (calc_fixed_position,
do_triangle_ccw, lp_setup_bin_triangle), lp_rast_tri_tmp.h (do_block_4, MULTISAMPLE), lp_scene.c
(fixed_sample_pos), lp_rast.c (lp_sample_pos_4x), lp_setup.c (lp_setup_add_scissor_planes),
lp_state_setup.c (init_args: pixel_center), lp_bld_interp.c (attribs_update_simple), lp_state_fs.c
(generate_fs_loop, generate_fragment), lp_surface.c (lp_blit), auxiliary/util/u_blitter.c and
u_simple_shaders.c (util_make_fs_msaa_resolve, util_make_fs_blit_msaa_depth). See notes/llvmpipe-msaa.md.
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
W, H = (64, 48) if QUICK else (100, 76)     # quick: one 64x64 tile; full: 2 x 2 tiles
NS = 4
# lp_rast.c lp_sample_pos_4x, from the pixel's lower-left corner (GL y up, FBO memory row 0 = y 0)
SAMPLE_POS = np.array([[0.375, 0.125], [0.875, 0.375], [0.125, 0.625], [0.625, 0.875]], F32)
# lp_scene.c: util_iround(pos * FIXED_ONE)
FIXED_SAMPLE_POS = np.rint(SAMPLE_POS.astype(F64) * 256).astype(np.int64)   # (96,32) (224,96) (32,160) (160,224)
BG_ID = F32(-3.0)


def f32(x):
    return F32(x)


def fma(a, b, c):
    """float32 fused multiply-add through float64 (the product of two float32 is exact in float64)."""
    return (np.asarray(a, F64) * np.asarray(b, F64) + np.asarray(c, F64)).astype(F32)


def minps(a, b):  # x86 minps: a < b ? a : b (NaN -> b)
    return np.where(a < b, a, b).astype(F32)


def maxps(a, b):  # x86 maxps: a > b ? a : b (NaN -> b)
    return np.where(a > b, a, b).astype(F32)


def to_unorm8(c):
    """fragment colour -> UNORM8 (lp_bld_conv.c): NaN -> 0, clamp to [0, 255] after *255, round half even."""
    v = np.asarray(c, F32) * F32(255.0)
    v = np.where(v > 0, v, F32(0))
    v = np.where(v < 255, v, F32(255))
    return np.rint(v).astype(np.int64)


def clear_unorm8(f):
    """glClear colour -> UNORM8 (util_format float_to_ubyte)."""
    f = F32(f)
    if not f > 0:
        return 0
    if f >= 1:
        return 255
    magic = np.array(F32(f * F32(255.0 / 256.0)) + F32(32768.0), F32)
    return int(magic.view(np.uint32) & 0xFF)


def clear_z24(d):
    z = float(F32(d))
    return 0xFFFFFF if z >= 1.0 else int(np.rint(max(z, 0.0) * 0xFFFFFF))


def mul_norm(a, b):
    ab = np.asarray(a, np.int64) * np.asarray(b, np.int64)
    return (ab + (ab >> 8) + 128) >> 8


U8_TO_F = F32(1.0 / 255.0)          # lp_build_unsigned_norm_to_float for 8 bits: x * (1/255)
Z24_TO_F = F32(1.0 / 16777215.0)    # same for 24 bits


# --------------------------------------------------------------------------
# the configuration of one case
# --------------------------------------------------------------------------
class Case:
    def __init__(self, name, tris, ms=True, depth_func="<", blend=None, viewport=None, scissor=None,
                 discard=False, depth_rb=False, clear=None, rule=(), offset=(0.0, 0.0)):
        self.name, self.tris, self.ms, self.depth_func, self.blend = name, tris, ms, depth_func, blend
        self.offset = (F32(offset[0]), F32(offset[1]))
        self.viewport = viewport or (0, 0, W, H)
        self.scissor, self.discard, self.depth_rb, self.rule = scissor, discard, depth_rb, set(rule)
        self.clear = clear  # (r, g, b, a, depth)


# --------------------------------------------------------------------------
# the model
# --------------------------------------------------------------------------
def window(p, vp):
    """JIT viewport transform: fma(x * (1/w), scale, translate) per component (no clipping in these cases)."""
    x, y, z, w = p
    oow = f32(f32(1) / w)
    sx, tx = f32(vp[2] / 2), f32(vp[0] + vp[2] / 2)
    sy, ty = f32(vp[3] / 2), f32(vp[1] + vp[3] / 2)
    return (fma(f32(x * oow), sx, tx), fma(f32(y * oow), sy, ty), fma(f32(z * oow), f32(0.5), f32(0.5)), oow)


def plane(a, v, center):
    """lp_state_setup.c calc_coef4 from the (re-ordered) window positions v; every op a float32 op, no FMA.
    a: (3,) vertex values. center: 0.0 with multisampling, 0.5 without (init_args pixel_center)."""
    (x0, y0, _, _), (x1, y1, _, _), (x2, y2, _, _) = v
    dx01, dy01, dx20, dy20 = f32(x0 - x1), f32(y0 - y1), f32(x2 - x0), f32(y2 - y0)
    ooa = f32(f32(1) / f32(f32(dx01 * dy20) - f32(dy01 * dx20)))
    dx20o, dy20o, dx01o, dy01o = f32(dx20 * ooa), f32(dy20 * ooa), f32(dx01 * ooa), f32(dy01 * ooa)
    da01, da20 = f32(a[0] - a[1]), f32(a[2] - a[0])
    dadx = f32(f32(da01 * dy20o) - f32(da20 * dy01o))
    dady = f32(f32(da20 * dx01o) - f32(da01 * dx20o))
    x0c, y0c = f32(x0 - f32(center)), f32(y0 - f32(center))
    a0 = f32(a[0] - f32(f32(dadx * x0c) + f32(dady * y0c)))
    return a0, dadx, dady


def polygon_offset(v, offset):
    """lp_do_offset_tri (lp_state_setup.c) on the re-ordered setup vertices; see llvmpipe-depth-state.md."""
    factor, units = offset
    (x0, y0, z0, _), (x1, y1, z1, _), (x2, y2, z2, _) = v
    dx01, dy01, dz01 = f32(x0 - x1), f32(y0 - y1), f32(z0 - z1)
    dx20, dy20, dz20 = f32(x2 - x0), f32(y2 - y0), f32(z2 - z0)
    ooa = f32(f32(1) / f32(f32(dx01 * dy20) - f32(dy01 * dx20)))
    res1 = f32(f32(dz20 * dy01) - f32(dy20 * dz01))
    res2 = f32(f32(dx20 * dz01) - f32(dz20 * dx01))
    dzdx, dzdy = abs(f32(res1 * ooa)), abs(f32(res2 * ooa))
    mx = dzdx if (dzdx > dzdy or np.isnan(dzdx) or np.isnan(dzdy)) else dzdy
    units_key = F32(F64(units) * (1.0 / ((1 << 24) - 1)) * 2.0)
    return f32(units_key + f32(mx * factor))


def edge_planes(X, Y):
    out = []
    for i in range(3):
        j = (i + 1) % 3
        dcdx, dcdy = Y[i] - Y[j], X[i] - X[j]
        c = dcdx * X[i] - dcdy * Y[i] + (1 if dcdx < 0 or (dcdx == 0 and dcdy > 0) else 0)
        out.append((c, dcdx, dcdy))
    return out


def raster_triangle(pos, col, tid, case, st):
    """One triangle: pos (3, 4) clip, col (3, 4) perspective varying, tid flat id (last vertex provoking).
    Updates st (the per-sample buffers) in place."""
    rule = case.rule
    ms = case.ms or "ms_ignored" in rule
    v = [window(p, case.viewport) for p in pos]
    off = F32(0.0) if ms and "snap_half" not in rule else F32(0.5)      # calc_fixed_position
    X = [int(np.rint(f32(f32(p[0] - off) * f32(256)))) for p in v]
    Y = [int(np.rint(f32(f32(p[1] - off) * f32(256)))) for p in v]
    area = (X[0] - X[1]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[0] - Y[1])
    if area == 0:
        return
    order = [0, 1, 2] if area > 0 else [1, 0, 2]                          # triangle_both, LAST provoking
    v = [v[i] for i in order]; X = [X[i] for i in order]; Y = [Y[i] for i in order]
    col = col[order]
    bx0, bx1 = min(X) >> 8, (max(X) - 1) >> 8
    by0, by1 = min(Y) >> 8, (max(Y) - 1) >> 8
    px0, px1, py0, py1 = max(bx0, 0), min(bx1, W - 1), max(by0, 0), min(by1, H - 1)
    if px0 > px1 or py0 > py1:
        return
    py, px = np.mgrid[py0:py1 + 1, px0:px1 + 1]
    px = px.astype(np.int64); py = py.astype(np.int64)
    planes = edge_planes(X, Y)
    # sample points in the snapped frame (1/256 pixel units)
    if ms:
        spx = FIXED_SAMPLE_POS[:, 0]
        spy = FIXED_SAMPLE_POS[:, 1] if "samples_yflip" not in rule else 256 - FIXED_SAMPLE_POS[:, 1]
        if "samples_at_centre" in rule:
            spx = spy = np.full(4, 128)
    else:
        spx = spy = np.zeros(4, np.int64)       # pixel centre (the 0.5 went into the snap offset)
    sx = 256 * px[..., None] + spx              # (h, w, 4)
    sy = 256 * py[..., None] + spy
    cov = np.ones(sx.shape, bool)
    for c, dcdx, dcdy in planes:
        cov &= (c - dcdx * sx + dcdy * sy) > 0
    # scissor planes (lp_setup_add_scissor_planes): only the GL scissor here (the framebuffer's own edges
    # cannot show); with multisampling the left and bottom planes are 127/256 too lax (adj = 127)
    if case.scissor is not None:
        s0x, s0y, sw, sh = case.scissor
        s1x, s1y = s0x + sw - 1, s0y + sh - 1
        adj = 127 if ms and "scissor_exact" not in rule else 0
        cov &= (-(((s0x - 1) << 8) + adj) + sx) > 0
        cov &= (((s1x << 8) + 127 + adj) - sx) > 0
        cov &= (-(((s0y - 1) << 8) + adj) + sy) > 0
        cov &= (((s1y << 8) + 127 + adj) - sy) > 0
        # ... but column s0x - 1 (row s0y - 1) is only rasterized when it lies in a 64x64 tile the triangle
        # is binned to: the bins come from the bounding box cut to the scissor (lp_setup_bin_triangle)
        if s0x % 64 == 0 and "scissor_no_tile_rule" not in rule:
            cov &= (px >= s0x)[..., None]
        if s0y % 64 == 0 and "scissor_no_tile_rule" not in rule:
            cov &= (py >= s0y)[..., None]
    if not ms:
        cov[...] = cov[..., :1]
    if not cov.any():
        return
    if ms:    # statistics only: pixels shaded at a centre that lies outside the triangle
        cen = np.ones(px.shape, bool)
        for c, dcdx, dcdy in planes:
            cen &= (c - dcdx * (256 * px + 128) + dcdy * (256 * py + 128)) > 0
        st["centre_outside"] += int((cov.any(-1) & ~cen).sum())
    # shading: once per pixel, at the pixel centre, also when the centre is outside the triangle
    if ms:
        # planes relative to the pixel corner (pixel_center 0); the JIT adds 0.5 (or the sample offset)
        half = "a0_at_half" in rule                       # ablation: the 1x rule
        center, shift = (F32(0.5), F32(-0.5)) if half else (F32(0.0), F32(0.0))
        pxf = (px.astype(F32) + F32(0.5) + shift).astype(F32)
        pyf = (py.astype(F32) + F32(0.5) + shift).astype(F32)
        sxf = (px.astype(F32)[..., None] + (SAMPLE_POS[:, 0] + shift)).astype(F32)
        syf = (py.astype(F32)[..., None] + (SAMPLE_POS[:, 1] + shift)).astype(F32)
    else:
        center = F32(0.5)                                 # planes relative to the pixel centre
        pxf, pyf = px.astype(F32), py.astype(F32)
    zpl = plane([p[2] for p in v], v, center)
    wpl = plane([p[3] for p in v], v, center)
    ev = lambda pl, x, y: fma(pl[2], y, fma(pl[1], x, pl[0]))
    wc = ev(wpl, pxf, pyf)
    zc = ev(zpl, pxf, pyf)
    off_z = polygon_offset(v, case.offset) if (case.offset[0] != 0 or case.offset[1] != 0) else None
    if off_z is not None:
        zc = (zc + off_z).astype(F32)          # lp_bld_interp.c:441-446, at the centre and at every sample
    vxf, vyf = pxf, pyf
    if ms and "centroid" in rule:      # ablation: varyings at the lowest covered sample of a partial pixel
        first = np.argmax(cov, -1)
        part = ~cov.all(-1)
        vxf = np.where(part, px.astype(F32) + SAMPLE_POS[first, 0], pxf).astype(F32)
        vyf = np.where(part, py.astype(F32) + SAMPLE_POS[first, 1], pyf).astype(F32)
    oow = (F32(1) / ev(wpl, vxf, vyf)).astype(F32)
    shaded = np.empty(px.shape + (4,), F32)
    for k in range(4):
        a = np.array([f32(col[i, k] * v[i][3]) for i in range(3)], F32)   # apply_perspective_corr
        shaded[..., k] = (ev(plane(a, v, center), vxf, vyf) * oow).astype(F32)
    fx = (F32(px + 0.5) + F32(py + 0.5) * F32(1024)).astype(F32)
    fl = np.stack([fx, zc, wc, np.full(px.shape, F32(tid))], -1)
    # depth per sample: the z plane at each sample position (z at the centre without multisampling)
    if ms and "z_at_centre" not in rule:
        zs = ev(zpl, sxf, syf)
        if off_z is not None:
            zs = (zs + (off_z if "offset_centre_only" not in rule else F32(0))).astype(F32)
    else:
        zs = np.repeat(zc[..., None], 4, -1)
    zcl = maxps(minps(zs, F32(1)), F32(0))
    z24 = np.rint((zcl * F32(16777215)).astype(F32)).astype(np.int64)
    ys, xs = slice(py0, py1 + 1), slice(px0, px1 + 1)
    keep = np.ones(px.shape, bool)
    if case.discard:
        keep = ((px * 7 + py * 3) % 11) != 0
    cov &= keep[..., None]
    zb = st["z24"][ys, xs]
    if case.depth_func is None:
        dpass = np.ones(cov.shape, bool)
    else:
        dpass = {"<": z24 < zb, "<=": z24 <= zb, ">": z24 > zb, ">=": z24 >= zb}[case.depth_func]
    if not ms and "msoff_depth_all" not in rule:
        # GL_MULTISAMPLE off on a 4x target: depth tested and written on sample 0 only, colour to all 4
        dpass = np.repeat(dpass[..., :1], 4, -1)
    wr = cov & dpass
    if case.depth_func is not None:
        if ms or "msoff_depth_all" in rule:
            zb[wr] = z24[wr]
        else:
            zb[..., 0] = np.where(wr[..., 0], z24[..., 0], zb[..., 0])
    s8 = to_unorm8(shaded)[..., None, :].repeat(4, -2)        # (h, w, 4 samples, 4 channels)
    sf = fl[..., None, :].repeat(4, -2)
    c8 = st["c8"][ys, xs]; cf = st["cf"][ys, xs]
    if case.blend == "additive":
        n8 = np.minimum(c8 + s8, 255)
        nf = (cf + sf).astype(F32)
    elif case.blend == "default":
        a8 = s8[..., 3:4]
        n8 = np.minimum(mul_norm(s8, a8) + mul_norm(c8, 255 - a8), 255)
        nf = cf                              # float attachment not compared in this case
    else:
        n8, nf = s8, sf
    c8[wr] = n8[wr]
    cf[wr] = nf[wr]


def model(case, rule=()):
    case = Case(case.name, case.tris, case.ms, case.depth_func, case.blend, case.viewport, case.scissor,
                case.discard, case.depth_rb, case.clear, tuple(case.rule | set(rule)), case.offset)
    r, g, b, a, d = case.clear
    st = {"c8": np.zeros((H, W, 4, 4), np.int64), "cf": np.zeros((H, W, 4, 4), F32),
          "z24": np.full((H, W, 4), clear_z24(d), np.int64), "centre_outside": 0}
    st["c8"][...] = [clear_unorm8(v) for v in (r, g, b, a)]
    st["cf"][...] = np.array([r, g, b, a], F32)
    for pos, col, tid in case.tris:
        for k in range(len(tid)):
            raster_triangle(pos[3 * k:3 * k + 3], col[3 * k:3 * k + 3], tid[k], case, st)
    st["resolve"] = resolve_model(st, case.rule)
    return st


def resolve_model(st, rule=()):
    """util_make_fs_msaa_resolve: sum = 0; for s in 0..3: sum += txf(s); out = sum * (1/4); then the usual
    colour output conversion. Depth: util_make_fs_blit_msaa_depth fetches sample 0 (no averaging) as a float
    and writes it as gl_FragDepth."""
    t = st["c8"].astype(F32) * U8_TO_F if "resolve_div255" not in rule else (st["c8"] / 255.0).astype(F32)
    if "resolve_int_avg" in rule:
        r8 = (st["c8"].sum(2) + 2) >> 2
    else:
        acc = t[:, :, 0]
        for s in range(1, 4):
            acc = (acc + t[:, :, s]).astype(F32)
        if "resolve_div4_double" in rule:
            r8 = to_unorm8((t.astype(F64).sum(2) / 4).astype(F32))
        else:
            r8 = to_unorm8((acc * F32(0.25)).astype(F32))
    f = st["cf"]
    if "resolve_pairwise" in rule:
        rf = (((f[:, :, 0] + f[:, :, 1]).astype(F32) + (f[:, :, 2] + f[:, :, 3]).astype(F32)).astype(F32)
              * F32(0.25)).astype(F32)
    else:
        acc = f[:, :, 0]
        for s in range(1, 4):
            acc = (acc + f[:, :, s]).astype(F32)
        rf = (acc * F32(0.25)).astype(F32)
    zf = (st["z24"][:, :, 0].astype(F32) * Z24_TO_F).astype(F32)
    if "depth_resolve_exact" in rule:
        rz = st["z24"][:, :, 0]
    elif "depth_resolve_avg" in rule:
        rz = np.rint(st["z24"].mean(2)).astype(np.int64)
    else:
        rz = np.rint((maxps(minps(zf, F32(1)), F32(0)) * F32(16777215)).astype(F32)).astype(np.int64)
    return {"r8": r8, "rf": rf, "rz": rz}


# --------------------------------------------------------------------------
# llvmpipe
# --------------------------------------------------------------------------
VS = """#version 330
in vec4 in_pos; in vec4 in_col; in float in_id;
out vec4 v_col; flat out float v_id;
void main() { gl_Position = in_pos; v_col = in_col; v_id = in_id; }"""
FS = """#version 330
in vec4 v_col; flat in float v_id;
layout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1;
void main() {
    DISCARD
    o0 = v_col;
    o1 = vec4(gl_FragCoord.x + gl_FragCoord.y * 1024.0, gl_FragCoord.z, gl_FragCoord.w, v_id);
}"""
VS_QUAD = "#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }"
FS_FETCH = """#version 330
uniform sampler2DMS t; uniform int s; out vec4 o;
void main() { o = texelFetch(t, ivec2(gl_FragCoord.xy), s); }"""
DISCARD = "if ((int(gl_FragCoord.x) * 7 + int(gl_FragCoord.y) * 3) % 11 == 0) discard;"


class GL:
    def __init__(self):
        self.ctx = ctx = moderngl.create_standalone_context(backend="egl", require=330)
        self.prog = ctx.program(vertex_shader=VS, fragment_shader=FS.replace("DISCARD", ""))
        self.prog_discard = ctx.program(vertex_shader=VS, fragment_shader=FS.replace("DISCARD", DISCARD))
        self.fetch = ctx.program(vertex_shader=VS_QUAD, fragment_shader=FS_FETCH)
        quad = np.array([-1, -1, 3, -1, -1, 3], "f4")
        self.quad = ctx.vertex_array(self.fetch, [(ctx.buffer(quad.tobytes()), "2f", "p")])
        self.t8 = ctx.texture((W, H), 4, samples=4)
        self.tf = ctx.texture((W, H), 4, samples=4, dtype="f4")
        self.td = ctx.depth_texture((W, H), samples=4)
        self.rbd = ctx.depth_renderbuffer((W, H), samples=4)
        self.fbo_dt = ctx.framebuffer([self.t8, self.tf], self.td)
        self.fbo_rb = ctx.framebuffer([self.t8, self.tf], self.rbd)
        self.out = ctx.texture((W, H), 4, dtype="f4")
        self.fbo_out = ctx.framebuffer([self.out])
        self.r8 = ctx.texture((W, H), 4)
        self.rf = ctx.texture((W, H), 4, dtype="f4")
        self.rd = ctx.depth_renderbuffer((W, H))
        self.fbo_res = ctx.framebuffer([self.r8, self.rf], self.rd)

    def fetch_samples(self, tex):
        res = []
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        self.fbo_out.use()
        tex.use(0)
        self.fetch["t"] = 0
        for s in range(NS):
            self.fetch["s"] = s
            self.quad.render(moderngl.TRIANGLES)
            res.append(np.frombuffer(self.fbo_out.read(components=4, dtype="f4"), F32).reshape(H, W, 4))
        return np.stack(res, 2)                       # (H, W, sample, 4)

    def run(self, case):
        ctx = self.ctx
        fbo = self.fbo_rb if case.depth_rb else self.fbo_dt
        fbo.viewport = case.viewport
        fbo.scissor = None
        fbo.use()
        fbo.clear(*case.clear[:4], depth=case.clear[4])   # (moderngl's clear obeys the scissor)
        fbo.scissor = case.scissor
        fbo.use()
        ctx.multisample = case.ms
        ctx.polygon_offset = (float(case.offset[0]), float(case.offset[1]))
        if case.depth_func is None:
            ctx.disable(moderngl.DEPTH_TEST)
        else:
            ctx.enable(moderngl.DEPTH_TEST); ctx.depth_func = case.depth_func
        if case.blend:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.ADDITIVE_BLENDING if case.blend == "additive" else moderngl.DEFAULT_BLENDING
        else:
            ctx.disable(moderngl.BLEND)
        prog = self.prog_discard if case.discard else self.prog
        for pos, col, tid in case.tris:
            data = np.zeros(len(pos), [("p", "f4", 4), ("c", "f4", 4), ("i", "f4")])
            data["p"], data["c"], data["i"] = pos, col, np.repeat(tid, 3)
            vao = ctx.vertex_array(prog, [(ctx.buffer(data.tobytes()), "4f 4f 1f", "in_pos", "in_col", "in_id")])
            vao.render(moderngl.TRIANGLES)
            vao.release()
        ctx.multisample = True
        ctx.polygon_offset = (0.0, 0.0)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        fbo.scissor = None
        self.fbo_res.use()                           # no scissor while blitting (the blit obeys it)
        self.fbo_res.clear(0.5, 0.5, 0.5, 0.5, depth=0.5)
        ctx.copy_framebuffer(self.fbo_res, fbo)
        ref = {"c8": np.rint(self.fetch_samples(self.t8) * 255).astype(np.int64),
               "cf": self.fetch_samples(self.tf)}
        if not case.depth_rb:
            ref["zf"] = self.fetch_samples(self.td)[..., 0]
        ref["r8"] = np.frombuffer(self.fbo_res.read(components=4, attachment=0), np.uint8).reshape(H, W, 4).astype(np.int64)
        ref["rf"] = np.frombuffer(self.fbo_res.read(components=4, attachment=1, dtype="f4"), F32).reshape(H, W, 4)
        ref["rzf"] = np.frombuffer(self.fbo_res.read(attachment=-1, components=1, dtype="f4"), F32).reshape(H, W)
        return ref


def same(a, b):
    return (a == b) | (np.isnan(a) & np.isnan(b))


def compare(ref, st, case):
    mid = st["cf"][..., 3]
    rid = ref["cf"][..., 3]
    r = {"samples": int(((mid != BG_ID) | (rid != BG_ID)).sum()),
         "coverage": 0 if case.blend == "default" else int((mid != rid).sum())}
    r["rgba8"] = int((ref["c8"] != st["c8"]).any(-1).sum())
    r["float"] = 0 if case.blend == "default" else int((~same(ref["cf"], st["cf"])).any(-1).sum())
    if "zf" in ref:
        r["z24"] = int((~same(ref["zf"], (st["z24"].astype(F32) * Z24_TO_F).astype(F32))).sum())
    else:
        r["z24"] = "-"
    rs = st["resolve"]
    r["res8"] = int((ref["r8"] != rs["r8"]).any(-1).sum())
    r["resf"] = 0 if case.blend == "default" else int((~same(ref["rf"], rs["rf"])).any(-1).sum())
    r["resz"] = int((ref["rzf"] != (rs["rz"].astype(F64) * (1.0 / 0xFFFFFF)).astype(F32)).sum())
    return r


# --------------------------------------------------------------------------
# triangle generators (clip positions, colours, ids)
# --------------------------------------------------------------------------
def tri_set(r, n, kind, start_id=1):
    if kind == "random":
        xy = r.uniform(-1, 1, (n, 3, 2))
    elif kind == "small":
        xy = r.uniform(-0.9, 0.9, (n, 1, 2)) + r.uniform(0.03, 0.15, (n, 1, 1)) * r.uniform(-1, 1, (n, 3, 2))
    elif kind == "subpixel":        # a fraction of a pixel to two pixels across
        c = r.uniform(-0.95, 0.95, (n, 1, 2))
        s = r.uniform(0.2, 2.0, (n, 1, 1)) / np.array([W / 2, H / 2])
        xy = c + s * r.uniform(-1, 1, (n, 3, 2))
    elif kind == "thin":            # long slivers
        a = r.uniform(-1, 1, (n, 1, 2)); b = r.uniform(-1, 1, (n, 1, 2))
        t = r.uniform(0, 1, (n, 1, 1))
        perp = np.stack([-(b - a)[..., 1], (b - a)[..., 0]], -1)
        cpt = a + t * (b - a) + perp * r.uniform(-0.03, 0.03, (n, 1, 1))
        xy = np.concatenate([a, b, cpt], 1)
    elif kind == "grid":            # vertices on the 1/8-pixel lattice: edges through sample points
        k = r.integers(0, 8 * W + 1, (n, 3, 1)); m = r.integers(0, 8 * H + 1, (n, 3, 1))
        c = r.integers(0, 8 * W, (n, 1, 1)); d = r.integers(0, 8 * H, (n, 1, 1))
        k = np.clip(c + (k - 4 * W) // 6, 0, 8 * W); m = np.clip(d + (m - 4 * H) // 6, 0, 8 * H)
        xy = np.concatenate([k / (4.0 * W) - 1, m / (4.0 * H) - 1], -1)
    else:
        raise ValueError(kind)
    xy = np.clip(xy, -1.0, 1.0)          # inside the clip volume: clipping is not this script's subject
    z = r.uniform(-1, 1, (n, 3, 1))
    pos = np.concatenate([xy, z, np.ones((n, 3, 1))], -1).reshape(-1, 4).astype(F32)
    col = r.uniform(0, 1, (3 * n, 4)).astype(F32)
    return pos, col, np.arange(start_id, start_id + n).astype(F32)


def mesh(r, nx, ny, start_id=1, jitter=0.35):
    """A jittered grid of shared-edge triangles covering [-0.9, 0.9]^2 (all the same winding)."""
    gx, gy = np.meshgrid(np.linspace(-0.9, 0.9, nx + 1), np.linspace(-0.9, 0.9, ny + 1))
    gx = gx + r.uniform(-jitter, jitter, gx.shape) * 1.8 / nx
    gy = gy + r.uniform(-jitter, jitter, gy.shape) * 1.8 / ny
    gx, gy = np.clip(gx, -0.99, 0.99), np.clip(gy, -0.99, 0.99)     # inside the clip volume (no clipping)
    gz = r.uniform(-0.5, 0.5, gx.shape)
    P = np.stack([gx, gy, gz, np.ones_like(gx)], -1)
    tris = []
    for j in range(ny):
        for i in range(nx):
            a, b, c, d = P[j, i], P[j, i + 1], P[j + 1, i], P[j + 1, i + 1]
            tris += [a, b, c, b, d, c] if (i + j) % 2 else [a, b, d, a, d, c]
    pos = np.array(tris, F32)
    n = len(pos) // 3
    col = r.uniform(0, 1, (3 * n, 4)).astype(F32)
    return pos, col, np.arange(start_id, start_id + n).astype(F32)


def perspective(r, n, start_id=1):
    pos, col, tid = tri_set(r, n, "random", start_id)
    pos[:, :2] *= F32(0.95)
    w = r.uniform(0.3, 4.0, (len(pos), 1)).astype(F32)
    return (pos * w).astype(F32), col, tid


def rand_clear(r):
    return tuple(float(F32(v)) for v in r.uniform(0, 1, 4)) + (float(F32(r.uniform(0.6, 1.0))),)


def cases(r):
    nt = 12 if QUICK else 40
    out = []
    kinds = ["random", "small", "subpixel", "thin", "grid"]
    for kind in kinds:
        for dfunc in ((("<",) if QUICK else ("<", "<=", ">"))):
            clear = rand_clear(r)
            if dfunc == ">":
                clear = clear[:4] + (0.0,)
            t = tri_set(r, nt if kind != "subpixel" else 4 * nt, kind)
            c = list(clear); c[3] = float(BG_ID)      # the float attachment's w marks the background
            out.append(Case(f"{kind} depth {dfunc}", [t], depth_func=dfunc, clear=tuple(c)))
    for nx, ny in ((6, 5), (13, 9)) if not QUICK else ((6, 5),):
        c = list(rand_clear(r)); c[3] = float(BG_ID)
        out.append(Case(f"mesh {nx}x{ny} shared edges, additive blend", [mesh(r, nx, ny)], depth_func=None,
                        blend="additive", clear=tuple(c)))
        c = list(rand_clear(r)); c[3] = float(BG_ID)
        out.append(Case(f"mesh {nx}x{ny} shared edges, depth <", [mesh(r, nx, ny)], clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    out.append(Case("perspective w in [0.3, 4]", [perspective(r, nt)], clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    out.append(Case("default blending (RGBA8 only)", [tri_set(r, nt, "small")], depth_func=None, blend="default",
                    clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    out.append(Case("discard (late depth test)", [tri_set(r, nt, "small")], discard=True, clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    full = np.array([[-1, -1, 0.3, 1], [1, -1, -0.2, 1], [-1, 1, 0.1, 1], [1, -1, -0.2, 1], [1, 1, 0.6, 1],
                     [-1, 1, 0.1, 1]], F32)
    quad = (full, r.uniform(0, 1, (6, 4)).astype(F32), np.array([5000.0, 5001.0], F32))
    out.append(Case("viewport beyond the framebuffer (+ whole tiles)", [quad, tri_set(r, nt, "random")],
                    viewport=(-13, -9, W + 26, H + 18), clear=tuple(c)))
    for off in ((1.5, 2.0),) if QUICK else ((1.5, 2.0), (-2.0, 0.0), (0.0, -300.0)):
        c = list(rand_clear(r)); c[3] = float(BG_ID)
        t = tri_set(r, nt, "small")
        out.append(Case(f"polygon offset {off}, every triangle drawn twice", [t, (t[0], t[1][::-1].copy(), t[2] + 1000)],
                        depth_func="<", offset=off, clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    out.append(Case("depth renderbuffer (resolve only)", [tri_set(r, nt, "small")], depth_rb=True, clear=tuple(c)))
    for k, sc in enumerate([(13, 9, 30, 22), (1, 1, 62, 46), (64, 7, 30, 60), (5, 64, 90, 10), (63, 65, 30, 9)]
                           if not QUICK else [(13, 9, 30, 22)]):
        c = list(rand_clear(r)); c[3] = float(BG_ID)
        out.append(Case(f"scissor {sc}", [tri_set(r, nt, "random")], scissor=sc, clear=tuple(c)))
    for kind in (("random", "subpixel") if QUICK else ("random", "subpixel", "grid")):
        c = list(rand_clear(r)); c[3] = float(BG_ID)
        out.append(Case(f"GL_MULTISAMPLE off, {kind}", [tri_set(r, nt if kind != "subpixel" else 4 * nt, kind)],
                        ms=False, clear=tuple(c)))
    c = list(rand_clear(r)); c[3] = float(BG_ID)
    out.append(Case("GL_MULTISAMPLE off, scissor (13, 9, 30, 22)", [tri_set(r, nt, "random")], ms=False,
                    scissor=(13, 9, 30, 22), clear=tuple(c)))
    return out


ABLATIONS = [
    ("sample y positions flipped (y down from the top of the pixel)", ("samples_yflip",), "ms"),
    ("coverage at the pixel centre for all 4 samples", ("samples_at_centre",), "ms"),
    ("snap with the 0.5 offset as without multisampling", ("snap_half",), "ms"),
    ("a0 at the pixel centre, x not offset by 0.5 (1x plane rule)", ("a0_at_half",), "ms"),
    ("z at the pixel centre for every sample", ("z_at_centre",), "ms"),
    ("varyings at the centroid (lowest covered sample) of partly covered pixels", ("centroid",), "ms"),
    ("scissor planes exact (no adj = 127)", ("scissor_exact",), "scissor"),
    ("scissor leak also across a tile boundary (scissor x or y a multiple of 64)", ("scissor_no_tile_rule",),
     "scissor"),
    ("polygon offset added to gl_FragCoord.z only, not to the sample z", ("offset_centre_only",), "offset"),
    ("GL_MULTISAMPLE ignored (off acts as on)", ("ms_ignored",), "msoff"),
    ("GL_MULTISAMPLE off: depth tested and written on all 4 samples", ("msoff_depth_all",), "msoff"),
    ("resolve: integer average (sum + 2) >> 2", ("resolve_int_avg",), "all"),
    ("resolve: texel = u8 / 255 (division)", ("resolve_div255",), "all"),
    ("resolve: exact mean in double", ("resolve_div4_double",), "all"),
    ("resolve RGBA32F: pairwise sum (s0+s1)+(s2+s3)", ("resolve_pairwise",), "all"),
    ("depth resolve keeps the Z24 of sample 0 exactly", ("depth_resolve_exact",), "all"),
    ("depth resolve averages the 4 samples", ("depth_resolve_avg",), "all"),
]


# --------------------------------------------------------------------------
# smaller facts, each checked once (printed as a table; a failed expectation counts as a mismatch)
# --------------------------------------------------------------------------
def extras(gl):
    import ctypes
    ctx = gl.ctx
    rows = []

    def check(what, got, expect):
        rows.append((what, got, expect, got == expect))

    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    gi = ctypes.POINTER(ctypes.c_int)
    fn = lambda name, *a: ctypes.CFUNCTYPE(None, *a)(egl.eglGetProcAddress(name.encode()))
    bind_rb = fn("glBindRenderbuffer", ctypes.c_uint, ctypes.c_uint)
    rb_param = fn("glGetRenderbufferParameteriv", ctypes.c_uint, ctypes.c_uint, gi)
    check("ctx.max_samples, max_integer_samples", (ctx.max_samples, ctx.max_integer_samples), (4, 4))
    got = []
    for n in (1, 2, 4):
        rb = ctx.renderbuffer((8, 8), 4, samples=n)
        bind_rb(0x8D41, rb.glo); v = ctypes.c_int(); rb_param(0x8D41, 0x8CAB, ctypes.byref(v))
        got.append((n, rb.samples, v.value))
        rb.release()
    check("renderbuffer(samples=n): (n, .samples, GL_RENDERBUFFER_SAMPLES)", got, [(1, 1, 4), (2, 2, 4), (4, 4, 4)])
    errs = []
    for n in (3, 8):
        try:
            ctx.renderbuffer((8, 8), 4, samples=n); errs.append("no error")
        except moderngl.Error as e:
            errs.append(str(e))
    check("renderbuffer(samples=3 / 8)", errs, ["the number of samples is invalid"] * 2)
    try:
        ctx.framebuffer([ctx.renderbuffer((8, 8), 4, samples=2)], ctx.depth_renderbuffer((8, 8), samples=4))
        msg = "no error"
    except moderngl.Error as e:
        msg = str(e)
    check("framebuffer(samples 2 colour, 4 depth)", msg, "invalid depth attachment")
    try:
        ctx.multisample; msg = "readable"
    except NotImplementedError:
        msg = "NotImplementedError"
    check("reading ctx.multisample", msg, "NotImplementedError")
    # fbo.read on a 4x framebuffer: GL_INVALID_OPERATION, nothing written
    ctx.error
    gl.fbo_dt.use(); gl.fbo_dt.clear(0.2, 0.4, 0.6, 0.8)
    gl.fbo_dt.read(components=4)
    check("fbo.read() on a 4x framebuffer: ctx.error", ctx.error, "GL_INVALID_OPERATION")
    # texelFetch: exact conversions and out-of-range samples
    fetched = gl.fetch_samples(gl.t8)
    u8 = np.rint(fetched * 255)
    check("texelFetch RGBA8 sample == float32(u8) * float32(1/255) (all samples)",
          bool(np.array_equal(fetched, (u8.astype(F32) * U8_TO_F).astype(F32))), True)
    outs = []
    for bad in (4, -1, 100):
        gl.fbo_out.use(); gl.t8.use(0); gl.fetch["t"] = 0; gl.fetch["s"] = bad
        gl.quad.render(moderngl.TRIANGLES)
        v = np.frombuffer(gl.fbo_out.read(components=4, dtype="f4"), F32)
        outs.append(bool((v == 0).all()))
    check("texelFetch with sample index 4, -1, 100 gives (0, 0, 0, 0)", outs, [True] * 3)
    # the blit obeys the scissor state the last fbo.use() left enabled
    gl.fbo_res.use(); gl.fbo_res.clear(0, 0, 0, 0, depth=0.5)
    gl.fbo_dt.scissor = (2, 3, 5, 4); gl.fbo_dt.use()
    ctx.copy_framebuffer(gl.fbo_res, gl.fbo_dt)
    gl.fbo_dt.scissor = None; gl.fbo_dt.use()
    res = np.frombuffer(gl.fbo_res.read(components=4), np.uint8).reshape(H, W, 4)
    check("copy_framebuffer after fbo.scissor = (2, 3, 5, 4); use(): pixels resolved", int((res[..., 3] > 0).sum()), 20)
    # 4x -> 4x copy and 1x -> 4x
    t8b = ctx.texture((W, H), 4, samples=4); fb = ctx.framebuffer([t8b]); fb.use(); fb.clear(0, 0, 0, 0)
    src = ctx.framebuffer([gl.t8])
    ctx.copy_framebuffer(fb, src)
    check("4x -> 4x copy_framebuffer: every sample exact", bool(np.array_equal(gl.fetch_samples(t8b), fetched)), True)
    data = np.random.default_rng(5).integers(0, 256, (H, W, 4), dtype=np.uint8)
    one = ctx.texture((W, H), 4, data=data.tobytes()); fone = ctx.framebuffer([one])
    ctx.copy_framebuffer(fb, fone)
    s4 = np.rint(gl.fetch_samples(t8b) * 255).astype(np.uint8)
    check("1x -> 4x copy_framebuffer: every sample = the pixel", bool((s4 == data[:, :, None, :]).all()), True)
    # mixed formats: RGBA8 4x -> RGBA32F 1x (unrounded float average), RGBA32F 4x -> RGBA8 1x
    f4 = ctx.texture((W, H), 4, dtype="f4"); ff4 = ctx.framebuffer([f4]); ff4.use(); ff4.clear(0.5, 0.5, 0.5, 0.5)
    ctx.copy_framebuffer(ff4, src)
    t = (np.rint(fetched * 255).astype(F32) * U8_TO_F).astype(F32)
    acc = t[:, :, 0]
    for k in range(1, 4):
        acc = (acc + t[:, :, k]).astype(F32)
    got = np.frombuffer(f4.read(), F32).reshape(H, W, 4)
    check("RGBA8 4x -> RGBA32F 1x: mismatches vs (sum of u8*(1/255)) * 0.25, unrounded",
          int((got != (acc * F32(0.25)).astype(F32)).any(-1).sum()), 0)
    fsrc = ctx.framebuffer([gl.tf])
    r8 = ctx.texture((W, H), 4); fr8 = ctx.framebuffer([r8]); fr8.use(); fr8.clear(0, 0, 0, 0)
    ctx.copy_framebuffer(fr8, fsrc)
    fv = gl.fetch_samples(gl.tf)
    acc = fv[:, :, 0]
    for k in range(1, 4):
        acc = (acc + fv[:, :, k]).astype(F32)
    got = np.frombuffer(r8.read(), np.uint8).reshape(H, W, 4).astype(np.int64)
    check("RGBA32F 4x -> RGBA8 1x: mismatches vs to_unorm8((sum of floats) * 0.25)",
          int((got != to_unorm8((acc * F32(0.25)).astype(F32))).any(-1).sum()), 0)
    # scissor leak across tile boundaries: a full-screen quad, count samples outside the box
    prog = ctx.program(vertex_shader=VS_QUAD, fragment_shader="#version 330\nout vec4 o; void main() { o = vec4(1.0); }")
    full = ctx.vertex_array(prog, [(ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, -1, 1, 1, -1, 1], "f4").tobytes()), "2f", "p")])
    big = ctx.texture((128, 128), 4, samples=4); fbig = ctx.framebuffer([big])
    out = ctx.texture((128, 128), 4, dtype="f4"); fout = ctx.framebuffer([out])
    got = []
    for sc in [(64, 64, 32, 32), (63, 65, 32, 32), (1, 1, 40, 40), (0, 0, 40, 40)]:
        fbig.scissor = None; fbig.use(); fbig.clear(0, 0, 0, 0); fbig.scissor = sc; fbig.use(); full.render()
        fbig.scissor = None; fbig.use()
        inside = np.zeros((128, 128), bool); inside[sc[1]:sc[1] + sc[3], sc[0]:sc[0] + sc[2]] = True
        leak = 0
        for smp in range(4):
            fout.use(); big.use(0); gl.fetch["t"] = 0; gl.fetch["s"] = smp; gl.quad.render(moderngl.TRIANGLES)
            v = np.frombuffer(fout.read(components=4, dtype="f4"), F32).reshape(128, 128, 4)[..., 0] > 0
            leak += int((v & ~inside).sum())
        got.append(leak)
    check("samples outside scissor (64,64,32,32), (63,65,32,32), (1,1,40,40), (0,0,40,40) on 128x128",
          got, [0, 129, 161, 0])
    # gl_PointCoord with multisampling: the 0.5 pixel offset of the point's plane is not removed
    vsp = "#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); gl_PointSize = 8.0; }"
    fsp = ("#version 330\nlayout(location = 0) out vec4 o0; layout(location = 1) out vec4 o1;\n"
           "void main() { o0 = o1 = vec4(gl_PointCoord, 0.0, 1.0); }")
    pp = ctx.program(vertex_shader=vsp, fragment_shader=fsp)
    pt = ctx.vertex_array(pp, [(ctx.buffer(np.array([0.0, 0.0], "f4").tobytes()), "2f", "p")])
    ctx.enable(moderngl.PROGRAM_POINT_SIZE)
    gl.fbo_dt.use(); gl.fbo_dt.clear(-1, -1, -1, -1); ctx.disable(moderngl.DEPTH_TEST); pt.render(moderngl.POINTS)
    ms = gl.fetch_samples(gl.tf)[:, :, 0, :]
    one1 = ctx.texture((W, H), 4, dtype="f4"); f1 = ctx.framebuffer([one1]); f1.use(); f1.clear(-1, -1, -1, -1)
    pt.render(moderngl.POINTS)
    ctx.disable(moderngl.PROGRAM_POINT_SIZE)
    o1 = np.frombuffer(one1.read(), F32).reshape(H, W, 4)
    both = (ms[..., 3] > 0) & (o1[..., 3] > 0)
    d = np.unique((ms - o1)[both][:, :2], axis=0)
    check("gl_PointCoord (4x) - gl_PointCoord (1x), point size 8", d.tolist(), [[0.0625, -0.0625]])
    return rows


def main():
    t0 = time.time()
    nseeds = int(sys.argv[sys.argv.index("--seeds") + 1]) if "--seeds" in sys.argv else 1
    gl = GL()
    print(f"llvmpipe: {gl.ctx.info['GL_RENDERER']}, {W}x{H} 4x, {'quick' if QUICK else 'full'} run, "
          f"{nseeds} seed(s)")
    keys = ["samples", "coverage", "rgba8", "float", "z24", "res8", "resf", "resz"]
    bad = 0
    tot = {k: 0 for k in keys}
    outside = 0
    for seed in range(2027, 2027 + nseeds):
        r = np.random.default_rng(seed)
        cs = cases(r)
        if seed == 2027:
            allc, refs = cs, []
        if seed == 2027 or nseeds <= 3:
            print(f"\nseed {seed}")
            print("| case | " + " | ".join(keys) + " |"); print("|---" * (len(keys) + 1) + "|")
        stot = {k: 0 for k in keys}
        for case in cs:
            ref = gl.run(case)
            if seed == 2027:
                refs.append(ref)
            st = model(case)
            outside += st["centre_outside"]
            res = compare(ref, st, case)
            for k in keys:
                if isinstance(res[k], int):
                    tot[k] += res[k]; stot[k] += res[k]
                    if k != "samples":
                        bad += res[k]
            if seed == 2027 or nseeds <= 3 or any(isinstance(res[k], int) and res[k] for k in keys[1:]):
                print(f"| {case.name} | " + " | ".join(str(res[k]) for k in keys) + " |")
        print(f"seed {seed} totals: " + ", ".join(f"{k} {stot[k]}" for k in keys))
    print("\n| **all seeds** | " + " | ".join(str(tot[k]) for k in keys) + " |")
    print(f"(fragments shaded at a pixel centre outside their triangle: {outside})")
    print("\nAblations (mismatching samples / resolved pixels over the cases the rule concerns)")
    print("| ablation | cases | coverage | rgba8 | float | z24 | res8 | resf | resz |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, rule, which in ABLATIONS:
        acc = {k: 0 for k in keys}; n = 0
        for case, ref in zip(allc, refs):
            sel = {"ms": case.ms, "scissor": case.scissor is not None and case.ms, "msoff": not case.ms, "offset": case.offset != (0, 0),
                   "all": True}[which]
            if not sel:
                continue
            n += 1
            res = compare(ref, model(case, rule), case)
            for k in keys:
                if isinstance(res[k], int):
                    acc[k] += res[k]
        print(f"| {label} | {n} | " + " | ".join(str(acc[k]) for k in keys[1:]) + " |")
    print("\nOther facts (moderngl API, texelFetch, blits, scissor across tiles, points)")
    print("| check | measured | expected | ok |"); print("|---|---|---|---|")
    for what, got, expect, ok in extras(gl):
        print(f"| {what} | {got} | {expect} | {'yes' if ok else '**NO**'} |")
        bad += 0 if ok else 1
    print(f"\n{time.time() - t0:.1f} s")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
