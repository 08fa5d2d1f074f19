"""Seeded random triangles straight in clip space, emulator vs Mesa llvmpipe, byte for byte.

Each seed draws 400 triangles in one call into a 96x80 framebuffer with the depth test on. The vertex
shader passes `in_pos` (x, y, z, w) through as gl_Position, so the clip-space positions are exactly
the ones generated: both signs of w (about one triangle in six has a vertex with w < 0), many
triangles crossing the x, y, near and far planes (clipped, no guard band), some entirely outside.
Colours are random per vertex (smooth, perspective-correct). No skip without EGL: the test fails.
"""
import moderngl
import numpy as np
import pytest

from pipeline.tools.compare import compare_images
from pipeline.tools.scene import library_program, render_both
from tests.scenes._scene_helpers import framebuffer

SIZE = (96, 80)
TRIANGLES = 400
SEEDS = [1, 2, 3, 4, 5, 6]


def random_triangles(seed):
    """(TRIANGLES * 3, 7) float32 rows: clip position (x, y, z, w), colour (r, g, b)."""
    rng = np.random.default_rng(seed)
    w_centre = rng.uniform(0.2, 3.0, TRIANGLES)
    centre = np.column_stack([rng.uniform(-1.4, 1.4, (TRIANGLES, 3)) * w_centre[:, None], w_centre])
    spread = rng.uniform(0.05, 1.6, TRIANGLES)
    pos = centre[:, None, :] + spread[:, None, None] * rng.normal(size=(TRIANGLES, 3, 4))
    colour = rng.uniform(0.05, 1.0, (TRIANGLES, 3, 3))
    return np.concatenate([pos, colour], axis=2).reshape(-1, 7).astype("f4")


def statistics(rows):
    """How many triangles have a vertex with w < 0, cross some clip plane, lie fully inside."""
    p = rows[:, :4].reshape(-1, 3, 4).astype(np.float64)
    x, y, z, w = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    outside = np.stack([x > w, -x > w, y > w, -y > w, -z > w, z > w], axis=-1)  # (T, 3, 6)
    inside = ~outside.any(axis=(1, 2))
    culled = outside.all(axis=1).any(axis=1)
    return {"negative_w": int((w < 0).any(axis=1).sum()), "inside": int(inside.sum()),
            "culled": int(culled.sum()), "clipped": int((~inside & ~culled).sum())}


class Scene:
    """A scene module stand-in for render_both."""

    def __init__(self, seed):
        self.rows = random_triangles(seed)

    def render(self, ctx):
        fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
        prog = library_program(ctx, "clip_space")
        vbo = ctx.buffer(self.rows.tobytes())
        ctx.vertex_array(prog, [(vbo, "4f 3f", "in_pos", "in_color")]).render(moderngl.TRIANGLES)
        return fbo


def test_generator_covers_the_hard_cases():
    for seed in SEEDS:
        stats = statistics(random_triangles(seed))
        assert stats["negative_w"] >= TRIANGLES // 8, stats
        assert stats["clipped"] >= TRIANGLES // 3, stats
        assert stats["inside"] >= TRIANGLES // 16, stats


@pytest.mark.gl
@pytest.mark.parametrize("seed", SEEDS)
def test_random_clip_space_triangles_match_llvmpipe(seed):
    emulator, reference = render_both(Scene(seed))
    report = compare_images(emulator, reference)
    summary = {k: report[k] for k in ("equal_pixels", "pixels", "coverage_mismatches", "emulator_only",
                                      "reference_only", "max_diff", "max_diff_at")}
    assert report["coverage_mismatches"] == 0, summary
    assert report["identical"], summary
    assert np.count_nonzero(reference[..., 3]) > report["pixels"] // 2  # most of the view was drawn
