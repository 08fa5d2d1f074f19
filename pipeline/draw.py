"""One draw call through every stage, in order (llvmpipe's draw -> setup -> rasterize -> shade):
vertex fetch and shading, primitive assembly, clipping, perspective divide and viewport, then
rasterization with the fragment stage, depth test and output merge. Each stage is its own module."""
from dataclasses import dataclass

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
    color_mask: np.ndarray


def vertex_sequence(index_data, element_size, first, count):
    """The vertex indices the draw walks through, in order: from the index buffer, or first..first+count."""
    if index_data is None:
        return np.arange(first, first + count, dtype=np.int64)
    dtype = {1: np.uint8, 2: np.uint16, 4: np.uint32}[element_size]
    available = len(index_data) // element_size
    if first + count > available:
        raise DrawError(f"the draw reads indices {first}..{first + count - 1} but the index buffer holds "
                        f"{available} indices of {element_size} bytes")
    return np.frombuffer(index_data, dtype=dtype, count=count, offset=first * element_size).astype(np.int64)


def fetch_attributes(program, bindings, vertex_ids, instances):
    """The shader's attributes as arrays, checking that every row the draw reads exists."""
    attributes = {}
    for variable in program.vertex.inputs:
        if variable.name in ("gl_VertexID", "gl_InstanceID"):
            continue
        binding = bindings[variable.name]
        data = binding.buffer.data
        rows = len(data) // binding.format.stride if binding.format.stride else 0
        if binding.format.divisor == 0:
            needed = int(vertex_ids.max()) + 1 if len(vertex_ids) else 0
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
        attributes[variable.name] = (array, binding.format.divisor)
    return attributes


def draw_triangles(compiled, bindings, uniforms, sequence, mode, instances, color, depth, view, state, indexed,
                   element_size):
    """Draw `instances` copies of the triangles over the vertex `sequence` into the colour and depth arrays."""
    program = compiled.program
    if len(sequence) and sequence.min() < 0:
        raise DrawError("negative vertex index")
    per_instance = any(b.format.divisor for b in bindings.values())
    segment_of_triangle, fetched = primitive_assembly.segments(mode, sequence, indexed, element_size, per_instance)
    vertex_ids = np.unique(np.concatenate([sequence, *fetched]))
    slots = np.searchsorted(vertex_ids, sequence)
    triangles = primitive_assembly.assemble(mode, len(sequence), instances, len(vertex_ids), slots)
    if len(triangles) == 0:
        return
    attributes = fetch_attributes(program, bindings, vertex_ids, instances)
    positions, varyings = vertex_stage.run(compiled, attributes, uniforms, vertex_ids, instances)
    through_pipeline = _segments_clipped(positions, vertex_ids, fetched, instances)[
        np.repeat(np.arange(instances), len(segment_of_triangle)) * len(fetched) + np.tile(segment_of_triangle, instances)]
    positions, varyings, computed_in_c, triangles, through_pipeline = clipping.clip_triangles(
        positions, varyings, triangles, through_pipeline, program.interpolation_modes)
    scale, translate = viewport.viewport_transform_constants(viewport.clamp_viewport(view))
    window = viewport.to_window(positions, computed_in_c, scale, translate)
    fragment_stage.run(compiled, triangles, through_pipeline, window, varyings, uniforms, color, depth, state)


def _segments_clipped(positions, vertex_ids, fetched, instances):
    """Per (instance, segment): did the segment fetch a vertex outside a clip plane? (flat index)"""
    codes = clipping.outcodes(positions).reshape(instances, len(vertex_ids))
    return np.array([[codes[i, np.searchsorted(vertex_ids, ids)].any() for ids in fetched]
                     for i in range(instances)]).reshape(-1)
