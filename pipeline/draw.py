"""One draw call through every stage, in order (llvmpipe's draw -> setup -> rasterize -> shade):
vertex fetch and shading, primitive assembly, clipping, perspective divide and viewport, then
rasterization with the fragment stage, depth test and output merge. Each stage is its own module; this one
plans a draw (DrawPlan) and drives its batches through them.

`draw_triangles` draws; `draw_triangles_timed` draws the same and adds each stage's time to a dict, running
the timing variants of the fragment loop (kernels.fragment_loop.STAGES) to split its fused stages;
`draw_triangles_recorded` draws the same with the loop's pixel-history variant (pipeline/history.py)."""
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from .api.constants import LINES, POINTS
from .geometry import clipping, primitive_assembly, unfilled, viewport
from .geometry.vertex_fetch import fetch_attributes
from .kernels import fragment_loop
from .kernels.jit import threads


BATCH_TRIANGLES = 1 << 16  # triangles per pass through the stages: memory stays bounded whatever the draw
KEPT_PLAN_TRIANGLES = 1 << 21  # draws up to this size keep their batches for the next frame (about 50 MiB)


@dataclass
class Batch:
    """One pass through the stages: `triangles` (T, 3) index the `vertex_ids` shaded for each of
    `instances` instances from `first_instance`; `segment_of_triangle` and the fetched slots say which
    triangles Mesa would send through its draw pipeline."""
    vertex_ids: np.ndarray
    triangles: np.ndarray
    segment_of_triangle: np.ndarray
    fetched_slots: np.ndarray     # the vertices each segment fetches, segment after segment
    fetched_starts: np.ndarray    # where each segment's run of fetched_slots starts (and a last end)
    first_instance: int
    instances: int
    first_primitive: int          # the draw's index of the batch's first triangle (or line, or point)
    vertex_outputs: dict = field(default_factory=dict)  # per compiled program: its VertexOutputs for this batch

    def __post_init__(self):
        self.n_per_instance = max(len(self.vertex_ids), 1)
        self.n_slots = len(self.vertex_ids) * self.instances

    def primitive_ids(self, sources, first_primitive):
        """(primitive in the draw, instance) of each of the rows `sources` of `triangles` (None: all rows), the
        draw's primitives counted from `first_primitive`."""
        rows = np.arange(len(self.triangles)) if sources is None else np.asarray(sources)
        per_instance = max(len(self.triangles) // self.instances, 1)
        return np.stack([first_primitive + self.first_primitive + rows % per_instance,
                         self.first_instance + rows // per_instance], axis=1).astype(np.int32)


@dataclass
class VertexOutputs:
    """What the vertex loop writes for a batch's (instance, vertex) slots: clip positions, varyings (one
    column per component), window coordinates (x, y, z, 1/w), outcodes and the gl_PointSize the shader wrote
    (when it writes one)."""
    positions: np.ndarray
    varyings: np.ndarray
    window: np.ndarray
    codes: np.ndarray
    point_sizes: np.ndarray

    @classmethod
    def of(cls, batch, compiled):
        """The batch's outputs for a program, made once and reused."""
        outputs = batch.vertex_outputs.get(id(compiled))
        if outputs is None or outputs[0] is not compiled:
            n = batch.n_slots
            outputs = batch.vertex_outputs[id(compiled)] = (compiled, cls(
                np.empty(n * 4, np.float32), np.empty(n * compiled.program.varying_width, np.float32),
                np.empty((n, 4), np.float32), np.empty(n, np.int32),
                np.empty(n if compiled.program.vertex.writes_point_size else 1, np.float32)))
        return outputs[1]


class DrawPlan:
    """Everything about a draw that does not depend on the shaders' results, reusable while the buffers and
    the draw's arguments stay the same. The draw is split into batches of whole segments
    (primitive_assembly.segments) of at most BATCH_TRIANGLES triangles (or instances of them), built one at
    a time, so memory does not grow with the draw; a draw of up to KEPT_PLAN_TRIANGLES keeps them, so that
    redrawing it is cheap."""

    def __init__(self, program, bindings, sequence, mode, instances, indexed, element_size, first_provoking=False,
                 first=0):
        self.sequence, self.mode, self.first_provoking = sequence, mode, first_provoking
        self.n_triangles = primitive_assembly.triangle_count(mode, len(sequence))
        self.attributes, self.ranges, self._kept = [], [], []
        if self.n_triangles == 0:
            return
        per_instance = any(b.format.divisor for b in bindings.values())
        self.segments = primitive_assembly.segments(mode, sequence, indexed, element_size, per_instance)
        whole_range = self.segments.whole_range
        largest = int(sequence.max()) if whole_range is None else whole_range[1]
        self.attributes = fetch_attributes(program, bindings, largest, instances, sequence if indexed else None, first)
        self.ranges = list(_batches(self.segments, self.n_triangles, instances))
        if self.n_triangles * instances <= KEPT_PLAN_TRIANGLES:
            self._kept = [self._batch(*batch_range) for batch_range in self.ranges]

    def __len__(self):
        return len(self.ranges)

    def __iter__(self):
        if self._kept:
            yield from self._kept
            return
        for batch_range in self.ranges:
            yield self._batch(*batch_range)

    def _batch(self, first_instance, n_instances, first_segment, last_segment):
        per_segment = self.segments.per_segment
        first = first_segment * per_segment
        last = min(last_segment * per_segment, self.n_triangles)
        corners = self.sequence[primitive_assembly.triangle_order(self.mode, len(self.sequence), first, last,
                                                                   self.first_provoking)]
        fetched = [self.segments.fetched(s) for s in range(first_segment, last_segment)]
        fetched_ids = np.concatenate(fetched)
        vertex_ids, slot_of = _shaded_vertices(corners, fetched_ids)
        return Batch(vertex_ids=vertex_ids.astype(np.int32),
                     triangles=primitive_assembly.assemble(slot_of(corners), n_instances, len(vertex_ids)),
                     segment_of_triangle=np.arange(first, last) // per_segment - first_segment,
                     fetched_slots=slot_of(fetched_ids),
                     fetched_starts=np.cumsum([0] + [len(f) for f in fetched]),
                     first_instance=first_instance, instances=n_instances, first_primitive=first)


def draw_triangles(kernels, plan, uniforms, colors, size, depth, state):
    """Draw the planned triangles into the colour arrays (one per attachment, as its format's RenderTarget
    writes it) and the depth array of a framebuffer of `size`. `kernels` maps a fragment-loop variant to the
    program's CompiledProgram for these attachments (only DRAW is used here), `uniforms` is (vertex,
    fragment) tuples of the uniform arrays in the shaders' order. The framebuffer is written in draw order
    whatever the batching, so the result does not depend on it. A draw of several batches that fails part way (an error, Ctrl-C)
    restores the framebuffer it was drawing into."""
    compiled = kernels[fragment_loop.DRAW]
    n_threads = 1 if compiled.debug else threads()
    with _restored_on_failure(plan, compiled, colors, depth):
        for batch in plan:
            primitives, _ = _geometry(compiled, plan, uniforms[0], batch, state)
            compiled.call_fragment_kernel(compiled.run_fragment_stage, *primitives, uniforms[1], colors, size, depth,
                                          state, n_threads)


def draw_triangles_recorded(kernels, plan, uniforms, colors, size, depth, state, recording, first_primitive=0):
    """draw_triangles with the pixel-history variant of the loop (kernels[HISTORY]), handing `recording`
    (history.DrawRecording) the fragments that reached its pixels; `first_primitive`: the index in the draw
    of the plan's first primitive (a draw with primitive restart has a plan per run). A batch whose records
    overflow their arrays is drawn again, from the framebuffer as it was, with arrays large enough."""
    compiled = kernels[fragment_loop.HISTORY]
    n_threads = 1 if compiled.debug else threads()
    arrays = (*colors, depth)
    with _restored_on_failure(plan, compiled, colors, depth):
        for batch in plan:
            primitives, sources = _geometry(compiled, plan, uniforms[0], batch, state)
            ids = batch.primitive_ids(sources, first_primitive)
            before = [a.copy() for a in arrays]
            while True:
                buffers = recording.buffers(ids)
                compiled.call_fragment_kernel(compiled.run_fragment_stage, *primitives, uniforms[1], colors, size,
                                              depth, state, n_threads, buffers)
                if recording.collect(buffers):
                    break
                for array, copy in zip(arrays, before):
                    array[...] = copy


def draw_triangles_timed(kernels, plan, uniforms, colors, size, depth, state, stage_times):
    """draw_triangles, adding each stage's seconds to stage_times (STAGES). The fused raster-and-fragment
    loop is timed by running its variants that stop after each stage, then the drawing one."""
    compiled = kernels[fragment_loop.DRAW]
    n_threads = 1 if compiled.debug else threads()
    with _restored_on_failure(plan, compiled, colors, depth):
        for batch in plan:
            start = time.perf_counter()
            outputs, outside = _vertex_stage(compiled, plan, uniforms[0], batch, state)
            after_vertex = time.perf_counter()
            primitives, _ = _clip_stage(compiled, batch, outputs, outside, state)
            _add(stage_times, "vertex", after_vertex - start)
            _add(stage_times, "clip", time.perf_counter() - after_vertex)
            cumulative = []
            for stage in fragment_loop.STAGES:  # each variant also runs the stages before its own
                variant = kernels[stage]
                start = time.perf_counter()
                variant.call_fragment_kernel(variant.run_fragment_stage, *primitives, uniforms[1], colors, size,
                                             depth, state, n_threads)
                cumulative.append(time.perf_counter() - start)
            for stage, before, after in zip(fragment_loop.STAGES, [0.0] + cumulative, cumulative):
                _add(stage_times, stage, max(after - before, 0.0))


STAGES = ("vertex", "clip") + fragment_loop.STAGES


def _add(stage_times, stage, seconds):
    stage_times[stage] = stage_times.get(stage, 0.0) + seconds


@contextmanager
def _restored_on_failure(plan, compiled, colors, depth):
    """Keeps a copy of the framebuffer while a draw of several batches (or a debug draw) runs, and puts it
    back if the draw fails part way."""
    arrays = (*colors, depth)
    saved = [a.copy() for a in arrays] if len(plan) > 1 or compiled.debug else None
    try:
        yield
    except BaseException:
        if saved is not None:
            for array, copy in zip(arrays, saved):
                array[...] = copy
        raise


def _batches(segments, n_triangles, instances):
    """(first instance, instance count, first segment, end segment) of each batch."""
    if n_triangles <= BATCH_TRIANGLES // 4:  # small meshes: several instances at a time
        step = max(1, BATCH_TRIANGLES // n_triangles)
        for first_instance in range(0, instances, step):
            yield first_instance, min(step, instances - first_instance), 0, segments.count
        return
    per_batch = max(1, BATCH_TRIANGLES // segments.per_segment)
    for instance in range(instances):
        for first in range(0, segments.count, per_batch):
            yield instance, 1, first, min(first + per_batch, segments.count)


def _vertex_stage(compiled, plan, vertex_uniforms, batch, state):
    scale, translate = viewport.viewport_transform_constants(state.viewport, state.depth_range)
    outputs = VertexOutputs.of(batch, compiled)
    outside = compiled.call_vertex_kernel(compiled.run_vertex_shader, batch, plan.attributes, vertex_uniforms,
                                          scale, translate, state.clip_planes, outputs)
    return outputs, outside   # outside: whether some vertex is outside a clip plane


_FRONT = np.ones(1, np.bool_)


def _clip_stage(compiled, batch, outputs, outside, state):
    """The batch's primitives after clipping, as the fragment loop takes them: (rows, through_pipeline, window,
    varyings, point sizes, line facing), and the batch row each comes from (None: the batch's rows as they are).
    A point whose centre is outside a clip plane is dropped, the others pass untouched (draw_pipe_clip.c
    clip_point); lines and triangles are clipped; in wireframe, triangles become the lines of their edges
    (unfilled.py), each with its triangle's face (other lines face front)."""
    n_slots = batch.n_slots
    window = outputs.window
    varyings = outputs.varyings.reshape(n_slots, -1)
    rows = batch.triangles
    scale, translate = viewport.viewport_transform_constants(state.viewport, state.depth_range)
    positions = outputs.positions.reshape(n_slots, 4)
    if state.wireframe:
        window, varyings, lines, facing, sources = unfilled.wireframe_lines(
            positions, window, varyings, rows, outputs.codes, compiled.program.interpolation_modes, scale, translate,
            state.first_provoking, state.cull_mode, state.front_is_ccw, state.wireframe_offset, state.offset_units,
            state.offset_factor)
        return (lines, np.zeros(len(lines), np.bool_), window, varyings, outputs.point_sizes, facing), sources
    not_through = np.zeros(len(rows), np.bool_)
    if not outside:
        facing = np.ones(len(rows), np.bool_) if compiled.primitive == LINES else _FRONT
        return (rows, not_through, window, varyings, outputs.point_sizes, facing), None
    if compiled.primitive == POINTS:
        sources = np.flatnonzero(outputs.codes[rows[:, 0]] == 0)
        rows = rows[sources]
        return (rows, not_through[:len(rows)], window, varyings, outputs.point_sizes, _FRONT), sources
    if compiled.primitive == LINES:
        window, varyings, lines, sources = clipping.clip_lines(positions, window, varyings, rows, outputs.codes,
                                                               compiled.program.interpolation_modes, scale, translate,
                                                               state.first_provoking)
        facing = np.ones(len(lines), np.bool_)
        return (lines, np.zeros(len(lines), np.bool_), window, varyings, outputs.point_sizes, facing), sources
    # some vertex is outside a clip plane: Mesa's pipeline and the clipper
    through_pipeline = clipping.through_pipeline(outputs.codes, batch.fetched_slots, batch.fetched_starts,
                                                 batch.segment_of_triangle, batch.instances, len(batch.vertex_ids))
    _, window, varyings, triangles, through_pipeline, sources = clipping.clip_triangles(
        positions, window, varyings, rows, outputs.codes, through_pipeline, compiled.program.interpolation_modes,
        scale, translate, state.first_provoking)
    return (triangles, through_pipeline, window, varyings, outputs.point_sizes, _FRONT), sources


def _geometry(compiled, plan, vertex_uniforms, batch, state):
    return _clip_stage(compiled, batch, *_vertex_stage(compiled, plan, vertex_uniforms, batch, state), state)


def _shaded_vertices(corners, fetched_ids):
    """The sorted vertex ids to shade, and a function mapping vertex ids to their slot among them."""
    low = min(int(corners.min()), int(fetched_ids.min()))
    span = max(int(corners.max()), int(fetched_ids.max())) - low + 1
    if span < 4 * (corners.size + fetched_ids.size) + (1 << 16):  # a lookup table beats sorting
        used = np.zeros(span, np.bool_)
        used[corners.reshape(-1) - low] = True
        used[fetched_ids - low] = True
        local = np.flatnonzero(used)
        table = np.zeros(span, np.int32)
        table[local] = np.arange(len(local), dtype=np.int32)
        return local + low, lambda ids: table[ids - low]
    vertex_ids = np.unique(np.concatenate([corners.reshape(-1), fetched_ids]))
    return vertex_ids, lambda ids: np.searchsorted(vertex_ids, ids)
