"""The clipper alone, against values worked out by hand."""
import numpy as np

from pipeline.geometry import clipping, viewport


VIEW = viewport.viewport_transform_constants((0, 0, 8, 8))


def clip(positions, varyings, triangles):
    """The clipper on its own, with window coordinates as the vertex stage gives them."""
    triangles = np.asarray(triangles, np.int32)
    window = viewport.to_window(positions, np.zeros(len(positions), np.bool_), *VIEW)
    return clipping.clip_triangles(positions, window, varyings, triangles, clipping.outcodes(positions),
                                   np.zeros(len(triangles), np.bool_), np.zeros(varyings.shape[1], np.int8), *VIEW, False)


def test_clip_triangle_against_right_plane():
    positions = np.array([[0, 0, 0, 1], [2, 0, 0, 1], [0, 1, 0, 1]], np.float32)
    colours = np.array([[0.0], [1.0], [0.5]], np.float32)
    out_pos, window, out_var, tris, through, sources = clip(positions, colours, [[0, 1, 2]])
    # x = w cuts edge v0-v1 at a = (1, 0) and edge v1-v2 at b = (1, 0.5): the quad (v0, a, b, v2) is
    # fanned as (p[i-1], p[i], p[0]): (a, b, v0), (b, v2, v0)
    assert out_pos[3:].tolist() == [[1, 0, 0, 1], [1, 0.5, 0, 1]]
    assert out_var[3:, 0].tolist() == [0.5, 0.75]
    assert window[3:].tolist() == [[8, 4, 0.5, 1], [8, 6, 0.5, 1]]  # x * (1/w) * 4 + 4, ...
    assert tris.tolist() == [[3, 4, 0], [4, 2, 0]]
    assert through.tolist() == [True, True]  # the clipper's output went through Mesa's draw pipeline
    assert sources.tolist() == [0, 0]        # both from input triangle 0


def test_clip_rejects_and_accepts_trivially():
    positions = np.array([[2, 0, 0, 1], [3, 0, 0, 1], [2, 1, 0, 1], [0, 0, 0, 1], [0.5, 0, 0, 1], [0, 0.5, 0, 1]],
                         np.float32)
    clipped = clip(positions, np.zeros((6, 0), np.float32), [[0, 1, 2], [3, 4, 5]])
    assert clipped[3].tolist() == [[3, 4, 5]]
    assert clipped[5].tolist() == [1]


def test_clip_behind_the_eye():
    # One vertex with w < 0 (behind the camera): the near plane z >= -w cuts both edges leaving it.
    positions = np.array([[0, 0, 0.5, 1], [0.5, 0, 0.5, 1], [0, 0, -2, -1]], np.float32)
    out_pos, _, _, tris, _, _ = clip(positions, np.zeros((3, 0), np.float32), [[0, 1, 2]])
    assert len(tris) == 2
    new = out_pos[3:]
    assert np.allclose(new[:, 2] + new[:, 3], 0, atol=1e-6)  # on the near plane
