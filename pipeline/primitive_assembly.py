"""Primitive assembly: turn a draw's vertex sequence into triangles, as index triples into the shaded
vertices. The vertex order of every triangle is llvmpipe's (lp_setup_vbuf.c, last-vertex provoking), which
matters for exactness: setup builds its plane equations from v0, v1, v2 in this order."""
import numpy as np

POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 0, 1, 2, 3, 4, 5, 6
TRIANGLE_MODES = (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)


def triangle_order(mode: int, count: int) -> np.ndarray:
    """(T, 3) positions in the vertex sequence 0..count-1 of each triangle, for one instance."""
    if mode == TRIANGLES:
        return np.arange(count - count % 3, dtype=np.int64).reshape(-1, 3)
    k = np.arange(max(count - 2, 0), dtype=np.int64)
    if mode == TRIANGLE_STRIP:
        odd = k & 1  # odd triangles swap their first two vertices, keeping the last one provoking
        return np.stack([k + odd, k + 1 - odd, k + 2], axis=1)
    if mode == TRIANGLE_FAN:
        return np.stack([np.zeros_like(k), k + 1, k + 2], axis=1)
    raise ValueError(f"primitive mode {mode} is not a triangle mode (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)")


def assemble(mode: int, count: int, instances: int, shaded_per_instance: int, slots: np.ndarray) -> np.ndarray:
    """Triangles of all instances, in draw order, as int32 indices into the shaded-vertex arrays.

    `slots[i]` is the shaded vertex (within one instance) of position i of the vertex sequence; the vertex
    stage shades `shaded_per_instance` vertices per instance, instance after instance.
    """
    per_instance = slots[triangle_order(mode, count)]
    offsets = (np.arange(instances, dtype=np.int64) * shaded_per_instance)[:, None, None]
    return (per_instance[None] + offsets).reshape(-1, 3).astype(np.int32)


# Mesa's draw module splits a draw into segments (draw_pt_vsplit.c, draw_split_tmp.h) and sends a whole
# segment through its pipeline (clip, then a float cull stage) as soon as one vertex it fetched is outside
# a clip plane (draw_pt_fetch_shade_pipeline_llvm.c); the triangles of other segments skip it. That cull
# stage can drop a nearly degenerate triangle that setup would keep, so exactness needs the segments.
LINEAR_SEGMENT = 4096    # vsplit->max_vertices for non-indexed draws
INDEXED_SEGMENT = 1024   # vsplit->segment_size (SEGMENT_SIZE)


def _segment_length(mode, count, limit):
    if mode == TRIANGLES:
        return min(limit, count) // 3 * 3
    return min(limit if mode == TRIANGLE_STRIP else INDEXED_SEGMENT, count)


def segments(mode: int, sequence: np.ndarray, indexed: bool, element_size: int, per_instance_attributes: bool):
    """(segment of each triangle of one instance, the vertex ids each segment fetches)."""
    count = len(sequence)
    n_triangles = len(triangle_order(mode, count))
    if indexed and count:
        low, high = int(sequence.min()), int(sequence.max())
        whole = count <= (LINEAR_SEGMENT if low == 0 and element_size == 2 else INDEXED_SEGMENT)
        if whole and high - low <= count - 1 and not per_instance_attributes:
            # vsplit_primitive: one segment fetching every vertex in [min_index, max_index]
            return np.zeros(n_triangles, np.int64), [np.arange(low, high + 1)]
    length = _segment_length(mode, count, INDEXED_SEGMENT if indexed else LINEAR_SEGMENT)
    if length >= count:
        return np.zeros(n_triangles, np.int64), [np.unique(sequence)]
    k = np.arange(n_triangles)
    if mode == TRIANGLES:
        step = length
        segment = 3 * k // step
        ranges = [(s, min(s + step, count)) for s in range(0, count, step)]
    else:  # strips and fans roll back two vertices between segments; fan segments refetch vertex 0
        step = length - 2
        segment = k // step
        ranges = [(s, min(s + length, count)) for s in range(0, count - 2, step)]
    first = sequence[:1] if mode == TRIANGLE_FAN else sequence[:0]
    fetched = [np.unique(np.concatenate([sequence[a:b], first])) for a, b in ranges]
    return segment, fetched
