"""Primitive assembly: turn a draw's vertex sequence into triangles, as index triples into the shaded
vertices. The vertex order of every triangle is llvmpipe's (lp_setup_vbuf.c, under either provoking-vertex
convention: notes/llvmpipe-depth-state.md section 3), which matters for exactness: setup builds its plane
equations from v0, v1, v2 in this order, and the provoking vertex is v2 (last) or v0 (first)."""
from dataclasses import dataclass

import numpy as np

from ..api.constants import LINE_LOOP, LINE_STRIP, LINES, POINTS, TRIANGLE_FAN, TRIANGLE_STRIP, TRIANGLES

TRIANGLE_MODES = (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)
LINE_MODES = (LINES, LINE_STRIP, LINE_LOOP)
DRAWN_MODES = (POINTS,) + LINE_MODES + TRIANGLE_MODES
# moderngl enables GL_PRIMITIVE_RESTART with index 0xFFFFFFFF (moderngl.cpp, context creation); Mesa restarts on
# it in draws of 4-byte indices only (main/varray.h _mesa_primitive_restart_index: a 1- or 2-byte index never
# equals it)
RESTART_INDEX, RESTART_INDEX_SIZE = 0xFFFFFFFF, 4


def restarted_ranges(sequence, element_size):
    """The [start, end) runs of an indexed draw's sequence between primitive-restart indices: each is drawn as a
    draw of its own (draw_pt.c draw_pt_arrays_restart), empty ones dropped."""
    if element_size != RESTART_INDEX_SIZE:
        return [(0, len(sequence))]
    cuts = np.flatnonzero(sequence == RESTART_INDEX)
    starts, ends = np.concatenate([[0], cuts + 1]), np.concatenate([cuts, [len(sequence)]])
    return [(int(a), int(b)) for a, b in zip(starts, ends) if b > a]


def primitive_of(mode: int) -> int:
    """What a mode draws: POINTS, LINES or TRIANGLES."""
    return POINTS if mode == POINTS else LINES if mode in LINE_MODES else TRIANGLES


def triangle_count(mode: int, count: int) -> int:
    """The primitives of a draw of `count` vertices: triangles, lines (each a row (v0, v1, v1) below) or
    points (a row (v, v, v))."""
    if mode == POINTS:
        return count
    if mode == LINES:
        return count // 2
    if mode == LINE_STRIP:
        return max(count - 1, 0)
    if mode == LINE_LOOP:
        return count if count >= 2 else 0
    return count // 3 if mode == TRIANGLES else max(count - 2, 0)


def triangle_order(mode: int, count: int, first: int = 0, last: int | None = None,
                   first_provoking: bool = False) -> np.ndarray:
    """(T, 3) positions in the vertex sequence 0..count-1 of triangles first..last-1 of one instance, as
    llvmpipe's setup receives them under the last-vertex convention or (first_provoking) the first."""
    last = triangle_count(mode, count) if last is None else last
    k = np.arange(first, last, dtype=np.int64)
    if mode == POINTS:           # a point as a row of its one vertex, so that points travel as triangles do
        return np.repeat(k[:, None], 3, axis=1)
    if mode in LINE_MODES:       # lines (2k, 2k+1); strips (k, k+1), a loop closed by (n-1, 0) (lp_setup_vbuf.c)
        start = 2 * k if mode == LINES else k
        end = start + 1
        if mode == LINE_LOOP:
            end = np.where(end == count, 0, end)
        return np.stack([start, end, end], axis=1)
    if mode == TRIANGLES:
        return (3 * k[:, None] + np.arange(3)).reshape(-1, 3)
    if mode == TRIANGLE_STRIP:
        odd = k & 1  # odd triangles swap two vertices, keeping the provoking one (GL: k + 2, or k) in place
        if first_provoking:
            return np.stack([k, k + 1 + odd, k + 2 - odd], axis=1)
        return np.stack([k + odd, k + 1 - odd, k + 2], axis=1)
    if mode == TRIANGLE_FAN:  # GL's provoking vertex: k + 2 (last) or k + 1 (first)
        if first_provoking:
            return np.stack([k + 1, k + 2, np.zeros_like(k)], axis=1)
        return np.stack([np.zeros_like(k), k + 1, k + 2], axis=1)
    raise ValueError(f"primitive mode {mode} is not a triangle mode (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)")


def assemble(corners: np.ndarray, instances: int, shaded_per_instance: int) -> np.ndarray:
    """Triangles of all instances, in draw order, as int32 indices into the shaded-vertex arrays.

    `corners` (T, 3) are the triangles' shaded vertices within one instance; the vertex stage shades
    `shaded_per_instance` vertices per instance, instance after instance.
    """
    offsets = (np.arange(instances, dtype=np.int64) * shaded_per_instance)[:, None, None]
    return (corners[None] + offsets).reshape(-1, 3).astype(np.int32)


# Mesa's draw module splits a draw into segments (draw_pt_vsplit.c, draw_split_tmp.h) and sends a whole
# segment through its pipeline (clip, then a float cull stage) as soon as one vertex it fetched is outside
# a clip plane (draw_pt_fetch_shade_pipeline_llvm.c); the triangles of other segments skip it. That cull
# stage can drop a nearly degenerate triangle that setup would keep, so exactness needs the segments.
LINEAR_SEGMENT = 4096    # vsplit->max_vertices for non-indexed draws
INDEXED_SEGMENT = 1024   # vsplit->segment_size (SEGMENT_SIZE)


@dataclass
class Segments:
    """The draw's segments: segment s holds triangles s*per_segment .. (s+1)*per_segment - 1 and fetches
    the vertex ids `fetched(s)` (an array, which may repeat ids)."""
    mode: int
    sequence: np.ndarray
    count: int              # segments
    per_segment: int        # triangles per segment
    whole_range: tuple | None = None   # vsplit_primitive: one segment fetching every id in [low, high]
    primitives: int = 0                # of the draw

    def fetched(self, s):
        if self.whole_range is not None:
            return np.arange(self.whole_range[0], self.whole_range[1] + 1)
        if self.count == 1:
            return self.sequence
        if self.mode == TRIANGLES:
            start = 3 * self.per_segment * s
            return self.sequence[start:start + 3 * self.per_segment]
        if self.mode == POINTS or self.mode in LINE_MODES:   # the vertices of its primitives
            first = self.per_segment * s
            rows = triangle_order(self.mode, len(self.sequence), first, min(first + self.per_segment, self.primitives))
            return self.sequence[np.unique(rows)]
        start = self.per_segment * s  # strips and fans roll back two vertices between segments
        ids = self.sequence[start:start + self.per_segment + 2]
        return np.concatenate([ids, self.sequence[:1]]) if self.mode == TRIANGLE_FAN else ids


def segments(mode: int, sequence: np.ndarray, indexed: bool, element_size: int,
             per_instance_attributes: bool) -> Segments:
    count = len(sequence)
    n_triangles = triangle_count(mode, count)
    if indexed and count:
        low, high = int(sequence.min()), int(sequence.max())
        whole = count <= (LINEAR_SEGMENT if low == 0 and element_size == 2 else INDEXED_SEGMENT)
        if whole and high - low <= count - 1 and not per_instance_attributes:
            return Segments(mode, sequence, 1, max(n_triangles, 1), (low, high))
    if mode == TRIANGLE_FAN:
        limit = INDEXED_SEGMENT
    else:
        limit = INDEXED_SEGMENT if indexed else LINEAR_SEGMENT
    per_segment = limit // 3 if mode == TRIANGLES else limit if mode == POINTS or mode in LINE_MODES else limit - 2
    if n_triangles <= per_segment:
        return Segments(mode, sequence, 1, max(n_triangles, 1), primitives=n_triangles)
    return Segments(mode, sequence, -(-n_triangles // per_segment), per_segment, primitives=n_triangles)
