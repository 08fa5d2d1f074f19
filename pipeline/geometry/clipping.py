"""Clipping in clip space against the six homogeneous planes (Sutherland-Hodgman), as Mesa's draw module
does it (auxiliary/draw/draw_pipe_clip.c, do_clip_tri): only against the planes some vertex is outside of,
one plane at a time, the new vertex interpolated from whichever end is nearer the plane, the polygon fanned
back into triangles (p[i-1], p[i], p[0]), or (p[0], p[i-1], p[i]) under the first-vertex convention, with the
provoking vertex's flat varyings on p[0] (draw_pipe_clip.c emit_poly).

Input and output are plain arrays: clip positions (V, 4), window coordinates (V, 4), varyings (V, K),
triangles (T, 3). Output vertices are the input ones followed by the clipper's new ones, whose window
coordinates Mesa computes with separately rounded C arithmetic (see viewport.py).
"""
import numpy as np
from ..kernels.jit import kernel
from ..shading.qualifiers import FLAT, NOPERSPECTIVE
from .viewport import window_of_clipped_vertex

MAX_POLYGON = 3 + 6  # each plane adds at most one vertex to a convex polygon

# Planes as (a, b, c, d): inside iff a*x + b*y + c*z + d*w >= 0, in Mesa's order (bit i of the outcode).
ALL_PLANES, XY_PLANES = 0b111111, 0b001111  # outcode bits; GL_DEPTH_CLAMP drops near and far (draw_context.c)
PLANES = np.array([[-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [0, 0, -1, 1]],
                  dtype=np.float32)


@kernel
def outcode(x, y, z, w):
    """Which planes the vertex is outside of (draw_llvm.c generate_clipmask: x > w, x + w < 0, ...). The
    compares are unordered, as LLVM's there: a NaN coordinate is outside every plane."""
    code = 0
    if not x <= w:
        code |= 1
    if not x + w >= 0:
        code |= 2
    if not y <= w:
        code |= 4
    if not y + w >= 0:
        code |= 8
    if not z + w >= 0:
        code |= 16
    if not z <= w:
        code |= 32
    return code


@kernel
def plane_distance(poly, i, plane):
    """dot4(clip_pos, plane) in float32, summed left to right."""
    d = poly[i, 0] * PLANES[plane, 0]
    d = d + poly[i, 1] * PLANES[plane, 1]
    d = d + poly[i, 2] * PLANES[plane, 2]
    return d + poly[i, 3] * PLANES[plane, 3]


@kernel
def interpolate_vertex(dst, j, src, start, end, t, modes):
    """dst[j] = start + t*(end - start) for the clip position and every varying (draw_pipe_clip.c interp);
    noperspective varyings use a t recomputed on the projected x (or y) coordinate."""
    for c in range(4):
        dst[j, c] = src[start, c] + t * (src[end, c] - src[start, c])
    t_screen = t
    for k in range(2):
        if src[end, k] != src[start, k]:
            end_coord = src[end, k] / src[end, 3]
            start_coord = src[start, k] / src[start, 3]
            new_coord = dst[j, k] / dst[j, 3]
            t_screen = (new_coord - start_coord) / (end_coord - start_coord)
            break
    for c in range(4, 4 + len(modes)):    # (columns after the varyings: unfilled.py's edge flags)
        tc = t_screen if modes[c - 4] == NOPERSPECTIVE else t
        dst[j, c] = src[start, c] + tc * (src[end, c] - src[start, c])


@kernel
def clip_polygon(poly, origin, n, mask, scratch, scratch_origin, modes):
    """Clip the n-vertex polygon in `poly` (rows: x y z w varyings...) against the planes in `mask`.
    `origin[i]` is the input vertex a row came from, or -1 for a new one. Returns the vertex count,
    with the result in `poly` / `origin` again; 0 when a NaN or infinite distance discards it.

    Rows may carry two more columns after the varyings, the edge flags of unfilled.py (draw_pipe_clip.c
    l.485-494): the flag of the polygon edge that starts at the row, which a new row takes from the row before
    it, and the vertex's own, false for a row made where the polygon goes out of a plane (an edge along a
    frustum plane is not drawn), the row before's where it comes in."""
    flagged = poly.shape[1] > 4 + len(modes)
    src, src_origin, dst, dst_origin = poly, origin, scratch, scratch_origin
    swapped = False
    for plane in range(6):
        if not (mask >> plane) & 1 or n < 3:
            continue
        for c in range(src.shape[1]):  # close the loop: row n repeats row 0
            src[n, c] = src[0, c]
        src_origin[n] = src_origin[0]
        out = 0
        d_prev = plane_distance(src, 0, plane)
        if not np.isfinite(d_prev):
            return 0
        for i in range(1, n + 1):
            d = plane_distance(src, i, plane)
            if not np.isfinite(d):
                return 0
            if d_prev >= 0:
                for c in range(src.shape[1]):
                    dst[out, c] = src[i - 1, c]
                dst_origin[out] = src_origin[i - 1]
                out += 1
                crosses = d < 0
            else:
                crosses = not d < 0
            if crosses:
                denom = d - d_prev
                if d < 0:  # going out
                    if -d < d_prev:
                        interpolate_vertex(dst, out, src, i, i - 1, d / denom, modes)
                    else:
                        interpolate_vertex(dst, out, src, i - 1, i, -d_prev / denom, modes)
                else:      # coming in
                    if -d_prev < d:
                        interpolate_vertex(dst, out, src, i - 1, i, -d_prev / denom, modes)
                    else:
                        interpolate_vertex(dst, out, src, i, i - 1, d / denom, modes)
                if flagged:
                    dst[out, -2] = src[i - 1, -2]
                    dst[out, -1] = 0.0 if d < 0 else src[i - 1, -1]
                dst_origin[out] = -1
                out += 1
            d_prev = d
        n = out
        src, dst = dst, src
        src_origin, dst_origin = dst_origin, src_origin
        swapped = not swapped
    if swapped:
        poly[:n] = src[:n]
        origin[:n] = src_origin[:n]
    return n


@kernel
def outcodes(positions):
    codes = np.empty(positions.shape[0], np.int32)
    for v in range(positions.shape[0]):
        codes[v] = outcode(positions[v, 0], positions[v, 1], positions[v, 2], positions[v, 3])
    return codes


@kernel
def through_pipeline(codes, fetched_slots, fetched_starts, segment_of_triangle, instances, per_instance):
    """Which triangles Mesa sends through its draw pipeline: those of a segment that fetched a vertex
    outside a clip plane (see primitive_assembly.segments), for each instance."""
    n_segments = len(fetched_starts) - 1
    outside = np.zeros((instances, n_segments), np.bool_)
    for i in range(instances):
        for s in range(n_segments):
            for k in range(fetched_starts[s], fetched_starts[s + 1]):
                if codes[i * per_instance + fetched_slots[k]] != 0:
                    outside[i, s] = True
                    break
    n = len(segment_of_triangle)
    result = np.empty(instances * n, np.bool_)
    for i in range(instances):
        for t in range(n):
            result[i * n + t] = outside[i, segment_of_triangle[t]]
    return result


@kernel
def clip_triangles(positions, window, varyings, triangles, codes, through_pipeline, modes, scale, translate,
                   first_provoking):
    """Clip every triangle (`codes`: the vertices' outcodes; `window`: their window coordinates). Returns
    (positions, window, varyings, triangles, through_pipeline, sources) of the clipped draw, the clipper's new
    vertices given window coordinates as Mesa's C code computes them; through_pipeline marks the triangles
    that Mesa sends through its draw pipeline (see primitive_assembly.segments), which the clipper's own
    output always is; sources[i] is the input triangle output triangle i comes from."""
    n_vertices, n_varyings = varyings.shape
    n_clipped = 0
    n_rejected = 0
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        if (codes[a] | codes[b] | codes[c]) != 0:
            if (codes[a] & codes[b] & codes[c]) == 0:
                n_clipped += 1
            else:
                n_rejected += 1
    if n_clipped == 0 and n_rejected == 0:  # nothing to do: no copies
        return positions, window, varyings, triangles, through_pipeline, np.arange(triangles.shape[0]).astype(np.int32)

    width = 4 + n_varyings
    capacity = n_vertices + n_clipped * (MAX_POLYGON + 1)
    out_positions = np.empty((capacity, 4), np.float32)
    out_varyings = np.empty((capacity, n_varyings), np.float32)
    out_window = np.empty((capacity, 4), np.float32)
    out_positions[:n_vertices] = positions
    out_window[:n_vertices] = window
    out_varyings[:n_vertices] = varyings
    out_triangles = np.empty((triangles.shape[0] + n_clipped * (MAX_POLYGON - 3), 3), np.int32)
    out_through_pipeline = np.empty(out_triangles.shape[0], np.bool_)
    out_sources = np.empty(out_triangles.shape[0], np.int32)

    poly = np.empty((MAX_POLYGON + 1, width), np.float32)
    scratch = np.empty((MAX_POLYGON + 1, width), np.float32)
    origin = np.empty(MAX_POLYGON + 1, np.int64)
    scratch_origin = np.empty(MAX_POLYGON + 1, np.int64)
    indices = np.empty(MAX_POLYGON, np.int64)
    n_out_vertices = n_vertices
    n_out = 0
    for t in range(triangles.shape[0]):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        mask = codes[a] | codes[b] | codes[c]
        if mask == 0:
            out_triangles[n_out, 0] = a
            out_triangles[n_out, 1] = b
            out_triangles[n_out, 2] = c
            out_through_pipeline[n_out] = through_pipeline[t]
            out_sources[n_out] = t
            n_out += 1
            continue
        if codes[a] & codes[b] & codes[c]:
            continue  # wholly outside one plane
        for k in range(3):
            v = triangles[t, k]
            for col in range(4):
                poly[k, col] = positions[v, col]
            for col in range(n_varyings):
                poly[k, 4 + col] = varyings[v, col]
            origin[k] = v
        n = clip_polygon(poly, origin, 3, mask, scratch, scratch_origin, modes)
        if n < 3:
            continue
        # Flat varyings come from the provoking vertex (the triangle's first or last); Mesa copies them onto
        # p[0], duplicating it when p[0] is some other input vertex (the copy keeps that vertex's window
        # position).
        provoking = a if first_provoking else c
        has_flat = False
        for col in range(n_varyings):
            if modes[col] == FLAT:
                has_flat = True
                poly[0, 4 + col] = varyings[provoking, col]
        for i in range(n):
            if origin[i] >= 0 and not (i == 0 and has_flat and origin[0] != provoking):
                indices[i] = origin[i]
                continue
            for col in range(4):
                out_positions[n_out_vertices, col] = poly[i, col]
            for col in range(n_varyings):
                out_varyings[n_out_vertices, col] = poly[i, 4 + col]
            if origin[i] < 0:
                window_of_clipped_vertex(out_window, n_out_vertices, poly[i, 0], poly[i, 1], poly[i, 2], poly[i, 3],
                                         scale, translate)
            else:  # provoking-vertex copy: keeps the window position the vertex stage gave it
                out_window[n_out_vertices] = window[origin[i]]
            indices[i] = n_out_vertices
            n_out_vertices += 1
        for i in range(2, n):  # p[0] is every fan triangle's provoking vertex
            first = 1 if first_provoking else 0
            out_triangles[n_out, first] = indices[i - 1]
            out_triangles[n_out, first + 1] = indices[i]
            out_triangles[n_out, 2 - 2 * first] = indices[0]
            out_through_pipeline[n_out] = True
            out_sources[n_out] = t
            n_out += 1
    return (out_positions[:n_out_vertices], out_window[:n_out_vertices], out_varyings[:n_out_vertices],
            out_triangles[:n_out], out_through_pipeline[:n_out], out_sources[:n_out])


@kernel
def clip_lines(positions, window, varyings, lines, codes, modes, scale, translate, first_provoking):
    """Clip every line (rows (v0, v1, v1)) as draw_pipe_clip.c clip_line does: each end outside a plane
    moves to the largest t of the planes it is outside of, interpolated from the two original ends, its window
    position computed in C (viewport.window_of_clipped_vertex), its flat varyings the provoking vertex's. A
    line wholly outside one plane, or whose t0 + t1 reaches 1, is dropped. Returns (window, varyings, lines,
    sources): sources[i], the input line output line i is."""
    n_vertices, n_varyings = varyings.shape
    n_new = 0
    for t in range(lines.shape[0]):
        if (codes[lines[t, 0]] | codes[lines[t, 1]]) != 0:
            n_new += 2
    if n_new == 0:
        return window, varyings, lines, np.arange(lines.shape[0]).astype(np.int32)
    width = 4 + n_varyings
    out_window = np.empty((n_vertices + n_new, 4), np.float32)
    out_varyings = np.empty((n_vertices + n_new, n_varyings), np.float32)
    out_window[:n_vertices] = window
    out_varyings[:n_vertices] = varyings
    out_lines = np.empty_like(lines)
    out_sources = np.empty(lines.shape[0], np.int32)
    ends = np.empty((2, width), np.float32)
    new = np.empty((1, width), np.float32)
    n_out_vertices, n_out = n_vertices, 0
    for t in range(lines.shape[0]):
        a, b = lines[t, 0], lines[t, 1]
        code_a, code_b = codes[a], codes[b]
        if (code_a | code_b) == 0:
            out_lines[n_out] = lines[t]
            out_sources[n_out] = t
            n_out += 1
            continue
        if code_a & code_b:
            continue
        for k, v in enumerate((a, b)):
            for col in range(4):
                ends[k, col] = positions[v, col]
            for col in range(n_varyings):
                ends[k, 4 + col] = varyings[v, col]
        t0 = t1 = np.float32(0.0)
        dropped = False
        for plane in range(6):
            if not ((code_a | code_b) >> plane) & 1:
                continue
            d0, d1 = plane_distance(ends, 0, plane), plane_distance(ends, 1, plane)
            if not (np.isfinite(d0) and np.isfinite(d1)):
                dropped = True
                break
            if d1 < 0:
                t = d1 / (d1 - d0)
                t1 = t1 if t1 > t else t
            if d0 < 0:
                t = d0 / (d0 - d1)
                t0 = t0 if t0 > t else t
            if t0 + t1 >= 1:
                dropped = True
                break
        if dropped:
            continue
        provoking = a if first_provoking else b
        out_lines[n_out, 0], out_lines[n_out, 1] = a, b
        for k in range(2):
            if (code_a if k == 0 else code_b) == 0:
                continue
            interpolate_vertex(new, 0, ends, k, 1 - k, t0 if k == 0 else t1, modes)
            window_of_clipped_vertex(out_window, n_out_vertices, new[0, 0], new[0, 1], new[0, 2], new[0, 3],
                                     scale, translate)
            for col in range(n_varyings):
                out_varyings[n_out_vertices, col] = varyings[provoking, col] if modes[col] == FLAT else new[0, 4 + col]
            out_lines[n_out, k] = n_out_vertices
            n_out_vertices += 1
        out_lines[n_out, 2] = out_lines[n_out, 1]
        out_sources[n_out] = t
        n_out += 1
    return out_window[:n_out_vertices], out_varyings[:n_out_vertices], out_lines[:n_out], out_sources[:n_out]
