"""NaN, infinite and huge positions: no crash, and the same pixels as llvmpipe (which discards a triangle
whose clip distances are NaN or infinite: draw_pipe_clip.c do_clip_tri)."""
import numpy as np
import pytest

from pipeline.tools.scene import library_program
from tests.helpers import on_both

pytestmark = pytest.mark.gl


def draw(ctx, positions, size=(32, 24)):
    colors = np.tile(np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1]], "f4"), (len(positions) // 3, 1))
    prog = library_program(ctx, "clip_space")
    vbo = ctx.buffer(np.concatenate([np.asarray(positions, "f4"), colors], 1).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "4f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer(size)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao.render()
    return np.frombuffer(fbo.read(components=4), np.uint8)


BASE = [[-0.8, -0.8, 0.0, 1.0], [0.8, -0.7, 0.2, 1.0], [0.1, 0.9, -0.3, 1.0]]
nan, inf = float("nan"), float("inf")
CASES = {
    "nan x": (0, 0, nan), "nan y": (1, 1, nan), "nan z": (2, 2, nan), "nan w": (0, 3, nan),
    "+inf x": (1, 0, inf), "-inf y": (2, 1, -inf), "+inf z": (0, 2, inf), "-inf w": (1, 3, -inf),
    "+inf w": (2, 3, inf), "huge x": (0, 0, 1e30), "huge w": (1, 3, 1e30), "tiny w": (2, 3, 1e-30),
}


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("also_clipped", [False, True])
def test_non_finite_and_huge_positions_match_llvmpipe(case, also_clipped):
    vertex, component, value = CASES[case]
    positions = [list(p) for p in BASE]
    positions[vertex][component] = value
    if also_clipped:  # a second copy that needs clipping for other reasons too
        other = [list(p) for p in positions]
        other[(vertex + 1) % 3][0] = 3.0
        positions += other
    emulated, expected = on_both(lambda ctx: draw(ctx, positions))
    assert np.array_equal(emulated, expected)
