"""The rasterizer's set-up alone: snapping, the fill rule, bounds, against values worked out by hand."""
import numpy as np

from pipeline.raster import rasterizer

f32 = np.float32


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
