"""One draw call through every stage, in order (llvmpipe's draw -> setup -> rasterize -> shade):
vertex fetch and shading, primitive assembly, clipping, perspective divide and viewport, then
rasterization with the fragment stage, depth test and output merge. Each stage is its own module."""
import time
from dataclasses import dataclass, field

import numpy as np

from . import clipping, fragment_stage, primitive_assembly, vertex_stage, viewport
from .formats import decode_field


class DrawError(ValueError):
    """A draw that cannot be carried out as asked: the message says which input is wrong."""


@dataclass
class FragmentState:
    """The fixed-function state the fragment loop reads."""
    cull_mode: int
    front_is_ccw: bool
    depth_test: bool
    depth_function: int
    depth_write: bool
    color_mask: tuple


def vertex_sequence(index_data, element_size, first, count):
    """The vertex indices the draw walks through, in order: from the index buffer, or first..first+count."""
    if index_data is None:
        return np.arange(first, first + count, dtype=np.int64)
    dtype = {1: np.uint8, 2: np.uint16, 4: np.uint32}[element_size]
    available = len(index_data) // element_size
    if first + count > available:
        raise DrawError(f"the draw reads indices {first}..{first + count - 1} but the index buffer holds "
                        f"{available} indices of {element_size} bytes")
    return np.frombuffer(index_data, dtype=dtype, count=count, offset=first * element_size)


def fetch_attributes(program, bindings, largest_vertex, instances):
    """The shader's attributes as arrays, checking that every row the draw reads exists."""
    attributes = {}
    for variable in program.vertex.inputs:
        if variable.name in ("gl_VertexID", "gl_InstanceID"):
            continue
        binding = bindings[variable.name]
        data = binding.buffer.data
        rows = len(data) // binding.format.stride if binding.format.stride else 0
        if binding.format.divisor == 0:
            needed = largest_vertex + 1
            what = f"vertex {needed - 1}"
        else:
            needed = (instances - 1) // binding.format.divisor + 1 if instances else 0
            what = f"instance {instances - 1}"
        if needed > rows:
            raise DrawError(f"attribute {variable.name!r}: the draw reads {what} but its buffer "
                            f"({len(data)} bytes, format {binding.format.text!r}) holds only {rows}")
        integer = variable.type in ("int", "bool")
        if integer != (binding.field.kind in ("i", "u")):
            raise DrawError(f"attribute {variable.name!r} is {variable.type} in the shader but its buffer "
                            f"format {binding.format.text!r} gives {'integers' if not integer else 'floats'}")
        array = decode_field(data, binding.format, binding.field, rows, variable.size, integer)
        attributes[variable.name] = (array.reshape(-1), binding.format.divisor)
    return attributes


STAGES = ("vertex", "clip", "setup", "raster", "fragment", "output")
stage_times = None  # set to a dict to accumulate seconds per stage (benchmarks --stages); slows draws


class _StageClock:
    """Adds the time since the last tick to stage_times[stage]."""

    def __init__(self):
        self.last = time.perf_counter()

    def tick(self, stage):
        now = time.perf_counter()
        stage_times[stage] = stage_times.get(stage, 0.0) + now - self.last
        self.last = now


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
    vertex_calls: dict = field(default_factory=dict)  # vertex_stage.run's arguments and outputs, per program


class DrawPlan:
    """Everything about a draw that does not depend on the shaders' results, reusable while the buffers and
    the draw's arguments stay the same. The draw is split into batches of whole segments
    (primitive_assembly.segments) of at most BATCH_TRIANGLES triangles (or instances of them), built one at
    a time, so memory does not grow with the draw; a draw of up to KEPT_PLAN_TRIANGLES keeps them, so that
    redrawing it is cheap."""

    def __init__(self, program, bindings, sequence, mode, instances, indexed, element_size):
        self.sequence, self.mode = sequence, mode
        self.n_triangles = primitive_assembly.triangle_count(mode, len(sequence))
        self.attributes, self.ranges, self._kept = {}, [], []
        if self.n_triangles == 0:
            return
        per_instance = any(b.format.divisor for b in bindings.values())
        self.segments = primitive_assembly.segments(mode, sequence, indexed, element_size, per_instance)
        whole_range = self.segments.whole_range
        largest = int(sequence.max()) if whole_range is None else whole_range[1]
        self.attributes = fetch_attributes(program, bindings, largest, instances)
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
        corners = self.sequence[primitive_assembly.triangle_order(self.mode, len(self.sequence), first, last)]
        fetched = [self.segments.fetched(s) for s in range(first_segment, last_segment)]
        fetched_ids = np.concatenate(fetched)
        vertex_ids, slot_of = _shaded_vertices(corners, fetched_ids)
        return Batch(vertex_ids=vertex_ids.astype(np.int32),
                     triangles=primitive_assembly.assemble(slot_of(corners), n_instances, len(vertex_ids)),
                     segment_of_triangle=np.arange(first, last) // per_segment - first_segment,
                     fetched_slots=slot_of(fetched_ids),
                     fetched_starts=np.cumsum([0] + [len(f) for f in fetched]),
                     first_instance=first_instance, instances=n_instances)


def draw_triangles(compiled, plan, uniforms, color, depth, view, state):
    """Draw the planned triangles into the colour and depth arrays. The framebuffer is written in draw
    order whatever the batching, so the result does not depend on it. A draw of several batches that fails
    part way (an error, Ctrl-C) restores the framebuffer it was drawing into."""
    saved = (color.copy(), depth.copy()) if len(plan) > 1 or compiled.debug else None
    try:
        for batch in plan:
            _draw_batch(compiled, plan.attributes, uniforms, batch, color, depth, view, state)
    except BaseException:
        if saved is not None:
            color[...], depth[...] = saved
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


def _draw_batch(compiled, attributes, uniforms, batch, color, depth, view, state):
    """One batch through every stage."""
    program = compiled.program
    clock = _StageClock() if stage_times is not None else None
    scale, translate = viewport.viewport_transform_constants(view)
    positions, varyings, window, codes, outside = vertex_stage.run(compiled, attributes, uniforms, batch, scale,
                                                                   translate)
    if clock:
        clock.tick("vertex")
    if outside:  # some vertex is outside a clip plane: Mesa's pipeline and the clipper
        through_pipeline = clipping.through_pipeline(codes, batch.fetched_slots, batch.fetched_starts,
                                                     batch.segment_of_triangle, batch.instances, len(batch.vertex_ids))
        _, window, varyings, triangles, through_pipeline = clipping.clip_triangles(
            positions, window, varyings, batch.triangles, codes, through_pipeline, program.interpolation_modes,
            scale, translate)
    else:
        triangles = batch.triangles
        through_pipeline = np.zeros(len(triangles), np.bool_)
    if clock:
        clock.tick("clip")
    arguments = (compiled, triangles, through_pipeline, window, varyings, uniforms, color, depth, state)
    if clock:  # the fused loop, run stopping after each of its stages in turn, then whole
        cumulative = []
        for limit in (1, 2, 3, 4):
            start = time.perf_counter()
            fragment_stage.run(*arguments, stage_limit=limit)
            cumulative.append(time.perf_counter() - start)
        for stage, before, after in zip(("setup", "raster", "fragment", "output"), [0.0] + cumulative, cumulative):
            stage_times[stage] = stage_times.get(stage, 0.0) + max(after - before, 0.0)
        return
    fragment_stage.run(*arguments)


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
