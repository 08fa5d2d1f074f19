"""Each stage alone, against values worked out by hand."""
import numpy as np
import pytest

from pipeline import clipping, culling, depth_test, output_merge, primitive_assembly, rasterizer, viewport
from pipeline.formats import FormatError, decode_field, parse_format

f32 = np.float32


# ---------------------------------------------------------------- formats

def test_parse_format_offsets_and_divisors():
    fmt = parse_format("3f 4f1 2x 2i /i")
    assert [(f.kind, f.size, f.count, f.offset) for f in fmt.fields] == [("f", 4, 3, 0), ("f", 1, 4, 12),
                                                                         ("i", 4, 2, 18)]
    assert fmt.stride == 26 and fmt.divisor == 1
    assert parse_format("2f8 /v").stride == 16


@pytest.mark.parametrize("text", ["3q", "", "5f", "3f /x", "3f2f", "0f"])
def test_parse_format_rejects(text):
    with pytest.raises(FormatError):
        parse_format(text)


def test_decode_normalized_bytes_and_defaults():
    fmt = parse_format("2f1 2x")
    data = bytes([0, 255, 9, 9, 51, 102, 9, 9])
    out = decode_field(data, fmt, fmt.fields[0], 2, 4, integer=False)
    # missing z, w take (0, 1); unsigned normalized bytes are c / 255
    assert out.tolist() == [[0.0, 1.0, 0.0, 1.0], [f32(51) / f32(255), f32(102) / f32(255), 0.0, 1.0]]


# ---------------------------------------------------------------- primitive assembly

def test_strip_keeps_last_vertex_provoking():
    order = primitive_assembly.triangle_order(primitive_assembly.TRIANGLE_STRIP, 5)
    assert order.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4]]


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


# ---------------------------------------------------------------- rasterizer

def covered_pixels(window_xy, width=8, height=8):
    """Pixels covered by one triangle, from the rasterizer's own setup functions."""
    s = [(rasterizer.snap(f32(x)), rasterizer.snap(f32(y))) for x, y in window_xy]
    area = rasterizer.signed_area(*s[0], *s[1], *s[2])
    if area == 0:
        return set()
    if area < 0:
        s[0], s[1] = s[1], s[0]
    edges = [rasterizer.edge_setup(*s[i], *s[(i + 1) % 3]) for i in range(3)]
    return {(px, py) for py in range(height) for px in range(width)
            if all(c - dcdx * 256 * px + dcdy * 256 * py > 0 for c, dcdx, dcdy in edges)}


def test_snap_rounds_half_to_even_in_sub_pixels():
    assert rasterizer.snap(f32(0.5)) == 0             # a pixel centre lands on 0
    assert rasterizer.snap(f32(1.5)) == 256
    assert rasterizer.snap(f32(0.5 + 1.5 / 256)) == 2  # 1.5 sub-pixels -> 2 (even)
    assert rasterizer.snap(f32(0.5 + 2.5 / 256)) == 2


def test_fill_rule_left_and_bottom_edges_inclusive():
    # A rectangle whose edges pass exactly through pixel centres x = 2.5, 5.5 and y = 1.5, 4.5, split into
    # two triangles: left and bottom edges are inclusive, right and top exclusive, the diagonal owned once.
    a, b, c, d = (2.5, 1.5), (5.5, 1.5), (5.5, 4.5), (2.5, 4.5)
    lower, upper = covered_pixels([a, b, c]), covered_pixels([a, c, d])
    assert not lower & upper
    assert lower | upper == {(x, y) for x in (2, 3, 4) for y in (1, 2, 3)}


def test_winding_does_not_change_coverage():
    tri = [(1.2, 0.7), (6.9, 2.1), (3.3, 7.4)]
    assert covered_pixels(tri) == covered_pixels(tri[::-1]) and covered_pixels(tri)


def test_degenerate_triangle_covers_nothing():
    assert covered_pixels([(1.0, 1.0), (3.0, 3.0), (5.0, 5.0)]) == set()


def test_pixel_bounds_are_clamped():
    assert rasterizer.pixel_bounds(-1000, 300, 5000, 8) == (0, 7)
    assert rasterizer.pixel_bounds(1, 255, 256, 8) == (1, 1)


# ---------------------------------------------------------------- culling

def test_ccw_has_negative_area_and_is_front_by_default():
    area = rasterizer.signed_area(0, 0, 256, 0, 0, 256)  # counter-clockwise with y up
    assert area < 0
    assert culling.is_front_facing(area, True) and not culling.is_front_facing(area, False)
    assert culling.is_culled(False, culling.CULL_BACK) and not culling.is_culled(True, culling.CULL_BACK)
    assert culling.is_culled(True, culling.CULL_FRONT_AND_BACK) and not culling.is_culled(True, culling.CULL_NONE)


# ---------------------------------------------------------------- depth and colour

def test_z24_conversion():
    assert depth_test.to_z24(f32(0.0)) == 0
    assert depth_test.to_z24(f32(1.0)) == 0xFFFFFF
    assert depth_test.to_z24(f32(0.5)) == 8388608      # 8388607.5 rounds to even
    assert depth_test.to_z24(f32(-3.0)) == 0 and depth_test.to_z24(f32(7.0)) == 0xFFFFFF
    assert depth_test.to_z24(f32("nan")) == 0xFFFFFF  # x86 minps(NaN, 1) is 1 (lp_build_clamp)
    assert depth_test.clear_value(0.5) == 8388608


def test_depth_functions():
    expected = {"0": (0, 0, 0), "<": (1, 0, 0), "==": (0, 1, 0), "<=": (1, 1, 0), ">": (0, 0, 1),
                "!=": (1, 0, 1), ">=": (0, 1, 1), "1": (1, 1, 1)}
    for name, results in expected.items():
        got = tuple(int(depth_test.passes(depth_test.FUNCTIONS[name], z, 5)) for z in (4, 5, 6))
        assert got == results, name


def test_unorm8_rounding():
    cases = {0.5: 128, 1.0: 255, 0.0: 0, 2.0: 255, -1.0: 0, 127.5 / 255: 128, 0.1: 26, float("nan"): 0}
    for value, byte in cases.items():
        assert output_merge.to_unorm8(f32(value)) == byte, value


# ---------------------------------------------------------------- clipping and viewport

VIEW = viewport.viewport_transform_constants((0, 0, 8, 8))


def clip(positions, varyings, triangles):
    """The clipper on its own, with window coordinates as the vertex stage gives them."""
    triangles = np.asarray(triangles, np.int32)
    window = viewport.to_window(positions, np.zeros(len(positions), np.bool_), *VIEW)
    return clipping.clip_triangles(positions, window, varyings, triangles, clipping.outcodes(positions),
                                   np.zeros(len(triangles), np.bool_), np.zeros(varyings.shape[1], np.int8), *VIEW)


def test_clip_triangle_against_right_plane():
    positions = np.array([[0, 0, 0, 1], [2, 0, 0, 1], [0, 1, 0, 1]], np.float32)
    colours = np.array([[0.0], [1.0], [0.5]], np.float32)
    out_pos, window, out_var, tris, through = clip(positions, colours, [[0, 1, 2]])
    # x = w cuts edge v0-v1 at a = (1, 0) and edge v1-v2 at b = (1, 0.5): the quad (v0, a, b, v2) is
    # fanned as (p[i-1], p[i], p[0]): (a, b, v0), (b, v2, v0)
    assert out_pos[3:].tolist() == [[1, 0, 0, 1], [1, 0.5, 0, 1]]
    assert out_var[3:, 0].tolist() == [0.5, 0.75]
    assert window[3:].tolist() == [[8, 4, 0.5, 1], [8, 6, 0.5, 1]]  # x * (1/w) * 4 + 4, ...
    assert tris.tolist() == [[3, 4, 0], [4, 2, 0]]
    assert through.tolist() == [True, True]  # the clipper's output went through Mesa's draw pipeline


def test_clip_rejects_and_accepts_trivially():
    positions = np.array([[2, 0, 0, 1], [3, 0, 0, 1], [2, 1, 0, 1], [0, 0, 0, 1], [0.5, 0, 0, 1], [0, 0.5, 0, 1]],
                         np.float32)
    tris = clip(positions, np.zeros((6, 0), np.float32), [[0, 1, 2], [3, 4, 5]])[3]
    assert tris.tolist() == [[3, 4, 5]]


def test_clip_behind_the_eye():
    # One vertex with w < 0 (behind the camera): the near plane z >= -w cuts both edges leaving it.
    positions = np.array([[0, 0, 0.5, 1], [0.5, 0, 0.5, 1], [0, 0, -2, -1]], np.float32)
    out_pos, _, _, tris, _ = clip(positions, np.zeros((3, 0), np.float32), [[0, 1, 2]])
    assert len(tris) == 2
    new = out_pos[3:]
    assert np.allclose(new[:, 2] + new[:, 3], 0, atol=1e-6)  # on the near plane


def test_viewport_transform_both_roundings():
    scale, translate = viewport.viewport_transform_constants((10, 20, 101, 51))
    assert scale.tolist() == [50.5, 25.5, 0.5] and translate.tolist() == [60.5, 45.5, 0.5]
    positions = np.array([[0.3, -0.7, 0.1, 0.9]] * 2, np.float32)
    window = viewport.to_window(positions, np.array([False, True]), scale, translate)
    oow = f32(1) / f32(0.9)
    x_ndc = f32(f32(0.3) * oow)
    fused = f32(np.float64(x_ndc) * np.float64(scale[0]) + np.float64(translate[0]))
    assert window[0, 0] == fused                                  # the JIT's fma
    assert window[1, 0] == f32(f32(x_ndc * scale[0]) + translate[0])  # the C path
    assert window[0, 3] == oow


def test_draw_stage_cull_counts_zero_determinant_as_back_facing():
    # draw_pipe_cull.c: a zero float determinant is culled only when back faces are
    collinear = (0.0, 0.0, 1.0, 1.0, 2.0, 2.0)
    assert culling.draw_stage_culls(*collinear, culling.CULL_BACK, True)
    assert not culling.draw_stage_culls(*collinear, culling.CULL_FRONT, True)
    ccw = (0.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    assert culling.draw_stage_culls(*ccw, culling.CULL_FRONT, True)
    assert not culling.draw_stage_culls(*ccw, culling.CULL_BACK, True)
