"""Primitive assembly: triangle order of lists, strips and fans, Mesa's segments, instances."""
import numpy as np

from pipeline.geometry import primitive_assembly


def test_strip_keeps_last_vertex_provoking():
    order = primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_STRIP, 5)
    assert order.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4]]


def test_first_vertex_convention_keeps_the_first_provoking():
    """GL's provoking vertices (strip k, fan k + 1) as llvmpipe's setup receives them: v0
    (notes/llvmpipe-depth-state.md section 3)."""
    strip = primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_STRIP, 5, first_provoking=True)
    assert strip.tolist() == [[0, 1, 2], [1, 3, 2], [2, 3, 4]]
    fan = primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_FAN, 5, first_provoking=True)
    assert fan.tolist() == [[1, 2, 0], [2, 3, 0], [3, 4, 0]]


def test_fan_and_list():
    assert primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_FAN, 5).tolist() == [[0, 1, 2], [0, 2, 3],
                                                                                            [0, 3, 4]]
    assert primitive_assembly.triangle_order(primitive_assembly.TRIANGLES, 7).tolist() == [[0, 1, 2], [3, 4, 5]]


def test_segments_follow_mesa_vsplit():
    # non-indexed lists: 4095-vertex segments; strips: 4096 with two vertices rolled back
    seg = primitive_assembly.segments(primitive_assembly.TRIANGLES, np.arange(9000), False, 4, False)
    assert (seg.count, seg.per_segment) == (3, 1365)
    assert [len(seg.fetched(s)) for s in range(3)] == [4095, 4095, 810]
    seg = primitive_assembly.segments(primitive_assembly.TRIANGLE_STRIP, np.arange(5000), False, 4, False)
    assert (seg.count, seg.per_segment) == (2, 4094) and seg.fetched(1).tolist() == list(range(4094, 5000))
    # an indexed draw whose index range is no wider than its count fetches the whole range at once
    seg = primitive_assembly.segments(primitive_assembly.TRIANGLES, np.array([4, 2, 6, 6, 2, 3]), True, 4, False)
    assert seg.count == 1 and seg.fetched(0).tolist() == [2, 3, 4, 5, 6]


def test_assemble_instances_offset_into_shaded_vertices():
    slots = np.array([0, 1, 2, 1], np.int64)  # an index buffer 5, 7, 9, 7 -> shaded vertices 0..2
    corners = slots[primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_STRIP, 4)]
    tris = primitive_assembly.assemble(corners, 2, 3)
    assert tris.tolist() == [[0, 1, 2], [2, 1, 1], [3, 4, 5], [5, 4, 4]]
