"""glGenerateMipmap as llvmpipe does it (measured in notes/llvmpipe-derivatives-lod.md section 3).

llvmpipe has no PIPE_CAP_GENERATE_MIPMAP (util/u_screen.c), so st_generate_mipmap (state_tracker/
st_gen_mipmap.c) calls util_gen_mipmap with a LINEAR filter (util/u_gen_mipmap.c): each level d is one
pipe->blit from the level d - 1 just made, the whole of it onto the whole of level d. lp_blit
(drivers/llvmpipe/lp_surface.c) hands that to util_blitter_blit (util/u_blitter.c), which draws a textured
rectangle through the ordinary rasteriser and fragment JIT: texcoords from the plane equations of its two
triangles, one bilinear CLAMP_TO_EDGE lookup per pixel on the 8-bit path for 'f1' and the float path for
'f2' and 'f4', stored as the render target's format. It is not a box filter. A cube's faces and an array's
layers are blitted one by one with the 2D rule; a 3D level is one trilinear blit per destination slice
(notes/llvmpipe-sampling-cube-array-3d-shadow.md sections 1.7, 3, 4).
"""
import numpy as np
from numba.extending import register_jitable

from ..kernels.denormals import flush_denormals, restore_fp_state

from ..kernels.jit import kernel
from ..raster.interpolation import PIXEL_CENTRE, evaluate, plane, setup_deltas
from ..raster.rasterizer import covered_span, edge_setup, pixel_bounds, signed_area, snap
from . import eight_bit, float_path
from . import texture_state as ts
from .texel_formats import FLOAT, UNORM8

# u_blitter.c's rectangle v0..v3 in window coordinates, (0, 0) (w, 0) (w, h) (0, h) in units of the level's
# size, with texcoords (0, 0) (1, 0) (1, 1) (0, 1): the source box over the source level's size
_CORNERS = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)
# lp_setup_vbuf.c rect(): the 4-vertex fan becomes triangles (v0, v1, v2) and (v0, v2, v3)
_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], np.int64)


def last_level(width, height, max_level, depth=1):
    """st_gen_mipmap.c compute_num_levels: the last level is floor(log2(largest side)), or MAX_LEVEL if lower;
    a 3D texture's depth is a side (main/teximage.c _mesa_get_tex_max_num_levels), a cube's faces and an
    array's layers are not."""
    return min(max_level, max(width, height, depth).bit_length() - 1)


def level_size(width, height, level):
    """A level's (width, height): each side halved, rounded down, at least 1."""
    return max(width >> level, 1), max(height >> level, 1)


def rectangle_window(width, height):
    """The rectangle's corners in window coordinates: u_blitter.c's NDC x / dst_w * 2 - 1 (C float) is -1 or 1
    here, which the viewport transform of a (0, 0, w, h) viewport takes exactly to 0 or w."""
    return _CORNERS * np.array([width, height], np.float32)


@kernel
def _draw_texcoords(window, texcoords, triangles, s, t):
    """s and t at every pixel centre of the rectangle, from the triangle that covers it: the fragment loop's
    setup (lp_setup_tri.c: snap, re-order a negative area to (v1, v0, v2), fill rule) and its plane equations
    (lp_state_setup.c, lp_bld_interp.c), with denormals flushed as llvmpipe's threads run."""
    fp_state = flush_denormals()
    height, width = s.shape
    for k in range(triangles.shape[0]):
        i0, i1, i2 = triangles[k, 0], triangles[k, 1], triangles[k, 2]
        sx0, sy0 = snap(window[i0, 0]), snap(window[i0, 1])
        sx1, sy1 = snap(window[i1, 0]), snap(window[i1, 1])
        sx2, sy2 = snap(window[i2, 0]), snap(window[i2, 1])
        if signed_area(sx0, sy0, sx1, sy1, sx2, sy2) < 0:
            i0, i1 = i1, i0
            sx0, sy0, sx1, sy1 = sx1, sy1, sx0, sy0
        c0, dcdx0, dcdy0 = edge_setup(sx0, sy0, sx1, sy1)
        c1, dcdx1, dcdy1 = edge_setup(sx1, sy1, sx2, sy2)
        c2, dcdx2, dcdy2 = edge_setup(sx2, sy2, sx0, sy0)
        px_first, px_last = pixel_bounds(sx0, sx1, sx2, width)
        py_first, py_last = pixel_bounds(sy0, sy1, sy2, height)
        x0, y0 = window[i0, 0], window[i0, 1]
        dx01, dy01, dx20, dy20 = setup_deltas(x0, y0, window[i1, 0], window[i1, 1], window[i2, 0], window[i2, 1])
        s_a0, s_dadx, s_dady = plane(texcoords[i0, 0], texcoords[i1, 0], texcoords[i2, 0],
                                     x0, y0, dx01, dy01, dx20, dy20, PIXEL_CENTRE)
        t_a0, t_dadx, t_dady = plane(texcoords[i0, 1], texcoords[i1, 1], texcoords[i2, 1],
                                     x0, y0, dx01, dy01, dx20, dy20, PIXEL_CENTRE)
        for py in range(py_first, py_last + 1):
            first, last = covered_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, px_first, px_last)
            fy = np.float32(py)
            for px in range(first, last + 1):
                fx = np.float32(px)
                s[py, px] = evaluate(s_a0, s_dadx, s_dady, fx, fy)
                t[py, px] = evaluate(t_a0, t_dadx, t_dady, fx, fy)
    restore_fp_state(fp_state)


def blit_texcoords(width, height):
    """(s, t), float32 arrays (height, width): the blit's texcoords at each pixel of a width x height level.
    Not always the ideal (x + 0.5) / width: 7 -> 3 gives s = 0.49999997 at x = 1."""
    s = np.empty((height, width), np.float32)
    t = np.empty((height, width), np.float32)
    _draw_texcoords(rectangle_window(width, height), _CORNERS, _TRIANGLES, s, t)
    return s, t


@register_jitable
def _bilinear_unorm8(source, z, x0, x1, ws, y0, y1, wt, c):
    """lp_bld_sample_aos.c on slice z: a rounding byte lerp along s on both rows, then along t."""
    lower = eight_bit.lerp(ws, np.int64(source[z, y0, x0, c]), np.int64(source[z, y0, x1, c]))
    upper = eight_bit.lerp(ws, np.int64(source[z, y1, x0, c]), np.int64(source[z, y1, x1, c]))
    return eight_bit.lerp(wt, lower, upper)


@register_jitable
def _bilinear_float(source, z, x0, x1, ws, y0, y1, wt, c):
    """lp_bld_sample_soa.c on slice z: fused lerps fma(w, b - a, a) along s on both rows, then along t."""
    lower = float_path.lerp(ws, source[z, y0, x0, c], source[z, y0, x1, c])
    upper = float_path.lerp(ws, source[z, y1, x0, c], source[z, y1, x1, c])
    return float_path.lerp(wt, lower, upper)


@kernel
def _filter_unorm8(source, s, t, r, trilinear, out):
    """lp_bld_sample_aos.c: CLAMP_TO_EDGE on bytes, 8-bit weights. source is (depth, height, width, components):
    a 2D level (trilinear False) is slice 0, filtered bilinearly; a 3D one is filtered on the two slices of r
    (weight from rne(r * depth * 256) - 128 like s and t), then lerped along r (lp_build_reduce_filter_3d).
    The byte goes out as it came (u8 / 255 -> unorm8 round-trips)."""
    fp_state = flush_denormals()
    depth, source_height, source_width, components = source.shape
    z0, z1, wr = eight_bit.linear_indices(r, depth, ts.CLAMP_TO_EDGE, False, 0)
    for y in range(out.shape[0]):
        for x in range(out.shape[1]):
            x0, x1, ws = eight_bit.linear_indices(s[y, x], source_width, ts.CLAMP_TO_EDGE, False, 0)
            y0, y1, wt = eight_bit.linear_indices(t[y, x], source_height, ts.CLAMP_TO_EDGE, False, 0)
            for c in range(components):
                if trilinear:
                    near = _bilinear_unorm8(source, z0, x0, x1, ws, y0, y1, wt, c)
                    far = _bilinear_unorm8(source, z1, x0, x1, ws, y0, y1, wt, c)
                    out[y, x, c] = eight_bit.lerp(wr, near, far)
                else:
                    out[y, x, c] = _bilinear_unorm8(source, 0, x0, x1, ws, y0, y1, wt, c)
    restore_fp_state(fp_state)


@kernel
def _filter_float(source, s, t, r, trilinear, out):
    """lp_bld_sample_soa.c: CLAMP_TO_EDGE in float32, x then y (then z: fma(fr, c1 - c0, c0), soa.c
    l.1678-1745, for a 3D level); denormal texels read as zero (DAZ). source as for _filter_unorm8."""
    fp_state = flush_denormals()
    depth, source_height, source_width, components = source.shape
    z0, z1, wr = float_path.linear_indices(r, depth, ts.CLAMP_TO_EDGE, False, 0)
    for y in range(out.shape[0]):
        for x in range(out.shape[1]):
            x0, x1, ws = float_path.linear_indices(s[y, x], source_width, ts.CLAMP_TO_EDGE, False, 0)
            y0, y1, wt = float_path.linear_indices(t[y, x], source_height, ts.CLAMP_TO_EDGE, False, 0)
            for c in range(components):
                if trilinear:
                    near = _bilinear_float(source, z0, x0, x1, ws, y0, y1, wt, c)
                    far = _bilinear_float(source, z1, x0, x1, ws, y0, y1, wt, c)
                    out[y, x, c] = float_path.lerp(wr, near, far)
                else:
                    out[y, x, c] = _bilinear_float(source, 0, x0, x1, ws, y0, y1, wt, c)
    restore_fp_state(fp_state)


def half_toward_zero(values):
    """float32 -> float16 rounded toward zero: lp_bld_conv.c lp_build_float_to_half's F16C vcvtps2ph with
    rounding mode 3 (truncate), which keeps tiny results as half denormals (FTZ does not apply to it). The
    nearest half, stepped one toward zero where it is farther from zero than the value; the step from inf
    lands on the largest finite half."""
    nearest = values.astype(np.float16)
    away = np.abs(nearest.astype(np.float32)) > np.abs(values)
    return (nearest.view(np.uint16) - away.astype(np.uint16)).view(np.float16)


def _blit(source, s, t, r, trilinear, storage):
    """One slice of a blit: the level at texcoords (s, t) (and r) filtered from `source` (depth, height, width,
    components), stored as the texture's format."""
    height, width = s.shape
    if storage == np.uint8:
        out = np.empty((height, width, source.shape[3]), np.uint8)
        _filter_unorm8(source, s, t, r, trilinear, out)
        return out
    out = np.empty((height, width, source.shape[3]), np.float32)
    _filter_float(source, s, t, r, trilinear, out)
    return half_toward_zero(out) if storage == np.float16 else out


def _as_filtered(source, storage):
    return source if storage == np.uint8 else source.astype(np.float32)     # a half to float32 is exact


def blit_level(source, width, height, storage):
    """One u_gen_mipmap.c blit: the width x height level filtered from `source` (height, width, components)."""
    s, t = blit_texcoords(width, height)
    return _blit(_as_filtered(source, storage)[None], s, t, np.float32(0.0), False, storage)


def slice_coordinates(source_depth, depth):
    """r of each destination slice of a 3D blit, in C float as util/u_blitter.c computes it (l.1900-1935,
    915-923): step = src depth / dst depth, off = (float)(0.5 / dst depth * src depth) in double,
    z = dz * step + off, r = z / src depth. 2:1 blends slice pairs half and half; 5 -> 2 reads slices 0, 1 at
    0.75 and 3, 4 at 0.25."""
    step = np.float32(source_depth) / np.float32(depth)
    off = np.float32(0.5 / depth * source_depth)
    return [(np.float32(np.float32(dz) * step) + off) / np.float32(source_depth) for dz in range(depth)]


def blit_level_3d(source, width, height, depth, storage):
    """u_gen_mipmap.c on a 3D texture: one trilinear CLAMP_TO_EDGE blit per destination slice, from `source`
    (depth, height, width, components); s and t from the 2D rectangle, r constant per slice."""
    s, t = blit_texcoords(width, height)
    source = _as_filtered(source, storage)
    return np.stack([_blit(source, s, t, r, True, storage) for r in slice_coordinates(source.shape[0], depth)])


def blit_layers(source, width, height, storage):
    """A cube's faces or an array's layers (layers, height, width, components), each with the 2D blit: with
    PIPE_CAP_SAMPLER_VIEW_TARGET the blitter views a cube as a 2D array (u_blitter.c:221, 1670) and draws
    one rectangle per layer, not seamless."""
    made = np.empty((source.shape[0], height, width, source.shape[3]), source.dtype)
    for layer in range(source.shape[0]):
        made[layer] = blit_level(source[layer], width, height, storage)
    return made


def can_generate(texel_format):
    """main/genmipmap.c _mesa_is_valid_generate_texture_mipmap_internalformat: not for integer formats
    (glGenerateMipmap then fails with GL_INVALID_OPERATION and makes nothing)."""
    return texel_format.kind in (UNORM8, FLOAT)


def generate(levels, base, max_level, texel_format, target=ts.TEXTURE_2D):
    """The levels after glGenerateMipmap with BASE_LEVEL `base` and MAX_LEVEL `max_level`: base + 1 to the last
    level, each blitted from the one before; the others as they were. Nothing changes when base >= max_level
    (genmipmap.c: nothing to do), when there is no level `base` (GL_INVALID_OPERATION, "zero size base
    image") or for a format it refuses. A level is (height, width, components) in 2D, (faces or layers,
    height, width, components) for a cube or an array, (depth, height, width, components) in 3D."""
    if base >= max_level or base >= len(levels) or not can_generate(texel_format):
        return levels
    storage = texel_format.storage
    height, width = levels[0].shape[-3:-1]
    depth = levels[0].shape[0] if target == ts.TEXTURE_3D else 1
    made = list(levels[:base + 1])
    for level in range(base + 1, last_level(width, height, max_level, depth) + 1):
        size = level_size(width, height, level)
        if target == ts.TEXTURE_2D:
            made.append(blit_level(made[-1], *size, storage))
        elif target == ts.TEXTURE_3D:
            made.append(blit_level_3d(made[-1], *size, max(depth >> level, 1), storage))
        else:
            made.append(blit_layers(made[-1], *size, storage))
    return made + list(levels[len(made):])
