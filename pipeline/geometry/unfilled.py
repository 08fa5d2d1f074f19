"""Wireframe (ctx.wireframe: glPolygonMode GL_LINE): every triangle through the draw module's stages as
llvmpipe runs them for unfilled polygons (notes/llvmpipe-lines.md section 7): clipped with edge flags (an edge
along a frustum plane is not drawn; clipping.clip_polygon), culled on the float determinant (zero counts as
back facing), offset per vertex and saturated when ctx.polygon_offset is on (draw_pipe_offset.c), its flat
varyings the provoking vertex's on all three (draw_pipe_flatshade.c), then its edges as lines (v2, v0),
(v0, v1), (v1, v2) (draw_pipe_unfilled.c), each carrying the triangle's face. The lines are drawn by the line
rasterizer (raster/lines.py)."""
import numpy as np

from ..kernels.jit import kernel
from ..shading.qualifiers import FLAT
from .clipping import MAX_POLYGON, clip_polygon
from .culling import CULL_BACK, CULL_FRONT, CULL_FRONT_AND_BACK
from .viewport import window_of_clipped_vertex

EDGE_0, EDGE_1, EDGE_2 = 1, 2, 4      # DRAW_PIPE_EDGE_FLAG_0..2: the edges v0-v1, v1-v2, v2-v0 of a triangle


@kernel
def wireframe_lines(positions, window, varyings, triangles, codes, modes, scale, translate, first_provoking,
                    cull_mode, front_is_ccw, polygon_offset, offset_units, offset_factor):
    """(window, varyings, lines (L, 3) rows (v0, v1, v1), front facing (L,), sources (L,): the triangle each line
    is an edge of) of the triangles' edges: three new vertices per drawn triangle (offset and flat-shaded), up
    to three lines each."""
    n_vertices, n_varyings = varyings.shape
    width = 4 + n_varyings + 2                          # and the two edge flags
    capacity = triangles.shape[0] * (MAX_POLYGON - 2) * 3
    out_window = np.empty((capacity, 4), np.float32)
    out_varyings = np.empty((capacity, n_varyings), np.float32)
    out_lines = np.empty((capacity, 3), np.int32)
    out_facing = np.empty(capacity, np.bool_)
    out_sources = np.empty(capacity, np.int32)
    poly = np.empty((MAX_POLYGON + 1, width), np.float32)
    scratch = np.empty((MAX_POLYGON + 1, width), np.float32)
    origin = np.empty(MAX_POLYGON + 1, np.int64)
    scratch_origin = np.empty(MAX_POLYGON + 1, np.int64)
    rows = np.empty((MAX_POLYGON, 4 + n_varyings), np.float32)   # the polygon's window positions and varyings
    corners = np.empty((3, 4 + n_varyings), np.float32)
    n_out_vertices = n_out = 0
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        mask = codes[a] | codes[b] | codes[c]
        if codes[a] & codes[b] & codes[c]:
            continue
        for k in range(3):
            v = triangles[t, k]
            for col in range(4):
                poly[k, col] = positions[v, col]
            for col in range(n_varyings):
                poly[k, 4 + col] = varyings[v, col]
            poly[k, width - 2] = poly[k, width - 1] = 1.0
            origin[k] = v
        n = clip_polygon(poly, origin, 3, mask, scratch, scratch_origin, modes) if mask else 3
        if n < 3:
            continue
        provoking = a if first_provoking else c
        for i in range(n):                          # window positions: the vertex stage's, or the clipper's
            if origin[i] >= 0:
                for col in range(4):
                    rows[i, col] = window[origin[i], col]
            else:
                window_of_clipped_vertex(rows, i, poly[i, 0], poly[i, 1], poly[i, 2], poly[i, 3], scale, translate)
            for col in range(n_varyings):
                rows[i, 4 + col] = varyings[provoking, col] if modes[col] == FLAT else poly[i, 4 + col]
        # a clipped polygon's fan (draw_pipe_clip.c emit_poly) and its triangles' header edge flags; an
        # unclipped triangle as it is, every edge flagged
        edge_first, edge_middle, edge_last = (EDGE_0, EDGE_1, EDGE_2) if first_provoking else (EDGE_2, EDGE_0, EDGE_1)
        flags = (edge_first if poly[0, width - 2] != 0 else 0) | edge_middle
        for i in range(2, n):
            if mask == 0:
                fan, triangle_flags = (0, 1, 2), EDGE_0 | EDGE_1 | EDGE_2
            else:
                if poly[i - 1, width - 2] == 0:
                    flags &= ~edge_middle
                if i == n - 1 and poly[i, width - 2] != 0:
                    flags |= edge_last
                fan = (0, i - 1, i) if first_provoking else (i - 1, i, 0)
                triangle_flags = flags
                flags = edge_middle
            for k in range(3):
                for col in range(4 + n_varyings):
                    corners[k, col] = rows[fan[k], col]
            ex, ey = corners[0, 0] - corners[2, 0], corners[0, 1] - corners[2, 1]
            fx, fy = corners[1, 0] - corners[2, 0], corners[1, 1] - corners[2, 1]
            det = ex * fy - ey * fx                     # draw_pipe_cull.c: zero counts as back facing
            front = (det > 0) if front_is_ccw else (det < 0)
            if cull_mode == CULL_FRONT_AND_BACK or (cull_mode == CULL_BACK and not front) or \
                    (cull_mode == CULL_FRONT and front):
                continue
            if polygon_offset:                          # draw_pipe_offset.c: per vertex, saturated
                ez, fz = corners[0, 2] - corners[2, 2], corners[1, 2] - corners[2, 2]
                inverse_det = np.float32(1.0) / det
                dzdx = abs((ey * fz - ez * fy) * inverse_det)
                dzdy = abs((ez * fx - ex * fz) * inverse_det)
                z_offset = offset_units + (dzdx if dzdx > dzdy else dzdy) * offset_factor
                for k in range(3):
                    z = corners[k, 2] + z_offset
                    corners[k, 2] = (np.float32(1.0) if z > 1 else z) if z > 0 else np.float32(0.0)
            first = n_out_vertices
            for k in range(3):
                for col in range(4):
                    out_window[n_out_vertices, col] = corners[k, col]
                for col in range(n_varyings):        # flatshade: the provoking corner's on all three
                    out_varyings[n_out_vertices, col] = corners[0 if first_provoking else 2, 4 + col] \
                        if modes[col] == FLAT else corners[k, 4 + col]
                n_out_vertices += 1
            for bit, start, end in ((EDGE_2, 2, 0), (EDGE_0, 0, 1), (EDGE_1, 1, 2)):
                if triangle_flags & bit and poly[fan[start], width - 1] != 0:
                    out_lines[n_out, 0] = first + start
                    out_lines[n_out, 1] = out_lines[n_out, 2] = first + end
                    out_facing[n_out] = front
                    out_sources[n_out] = t
                    n_out += 1
    return (out_window[:n_out_vertices], out_varyings[:n_out_vertices], out_lines[:n_out],
            out_facing[:n_out], out_sources[:n_out])
