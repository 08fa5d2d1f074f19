"""moderngl behaviours the API mirrors, each checked against moderngl itself (the same calls on both)."""
import moderngl
import numpy as np
import pytest

from pipeline.tools.scene import library_program
from tests.helpers import on_both

pytestmark = pytest.mark.gl


def agree(run):
    """run(ctx) gives the same result on the emulator as on OpenGL; returns it."""
    emulated, expected = on_both(run)
    assert emulated == expected
    return emulated


def triangle_vao(ctx, colour=(1.0, 0.5, 0.25)):
    prog = library_program(ctx, "color")
    prog["mvp"].write(np.identity(4, dtype="f4").tobytes())
    data = np.array([[-1, -1, 0, *colour], [3, -1, 0, *colour], [-1, 3, 0, *colour]], "f4")
    vbo = ctx.buffer(data.tobytes())
    return ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")]), vbo


def test_buffer_write_between_draws_is_seen():
    def run(ctx):
        vao, vbo = triangle_vao(ctx)
        fbo = ctx.simple_framebuffer((4, 4))
        fbo.use()
        vao.render()
        first = fbo.read(components=4)
        vbo.write(np.array([[-1, -1, 0, 0, 1, 0], [3, -1, 0, 0, 1, 0], [-1, 3, 0, 0, 1, 0]], "f4").tobytes())
        vao.render()
        return first, fbo.read(components=4)
    first, second = agree(run)
    assert first != second


def test_viewport_belongs_to_the_framebuffer_and_clear_ignores_it():
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        big, small = ctx.simple_framebuffer((8, 6)), ctx.simple_framebuffer((5, 3))
        big.use()
        ctx.viewport = (2, 1, 3, 2)
        small.use()
        small_viewport = tuple(ctx.viewport)
        big.use()
        big.clear(0.2, 0.4, 0.6, 1.0)  # the whole framebuffer, whatever the viewport
        vao.render()
        big.clear(0.0, 0.0, 1.0, 1.0, viewport=(0, 0, 2, 2))  # a given viewport: scissored
        return tuple(ctx.viewport), small_viewport, big.read(components=4)
    agree(run)


def test_masks_and_read_options():
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        fbo = ctx.simple_framebuffer((3, 3))
        fbo.use()
        fbo.clear(0.1, 0.2, 0.3, 0.4, depth=0.25)
        fbo.depth_mask = False
        fbo.clear(0.9, 0.9, 0.9, 0.9, depth=1.0)  # colour cleared, depth kept
        fbo.color_mask = (True, False, True, False)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="
        vao.render()  # z = 0.5 > 0.25: fails the test
        ctx.depth_func = ">"
        vao.render()  # passes; only red and blue written
        return (fbo.read(), fbo.read(components=4, alignment=4), fbo.read(components=1, viewport=(1, 1, 2, 2)),
                fbo.read(attachment=-1, components=1, dtype="f4"))
    agree(run)


def test_triangle_strip_and_fan_with_first():
    def run(ctx):
        prog = library_program(ctx, "clip_space")
        rng = np.random.default_rng(2)
        data = np.concatenate([rng.uniform(-1, 1, (9, 2)), np.zeros((9, 1)), np.ones((9, 1)), rng.random((9, 3))], 1)
        vao = ctx.vertex_array(prog, [(ctx.buffer(data.astype("f4").tobytes()), "4f 3f", "in_pos", "in_color")])
        fbo = ctx.simple_framebuffer((24, 16))
        fbo.use()
        vao.render(moderngl.TRIANGLE_STRIP, vertices=6, first=2)
        vao.render(moderngl.TRIANGLE_FAN, vertices=5, first=1)
        return fbo.read(components=4)
    agree(run)


def test_color_mask_takes_effect_at_use_or_clear_as_in_moderngl():
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        fbo = ctx.simple_framebuffer((3, 3))
        fbo.use()
        fbo.clear(0.9, 0.9, 0.9, 0.9, depth=0.75)
        fbo.color_mask = (True, False, True, False)
        vao.render()  # moderngl has not applied the mask yet: every channel written
        first = fbo.read(components=4)
        fbo.clear(0.5, 0.5, 0.5, 0.5)  # applies it: only red and blue cleared, and from now on drawn
        vao.render()
        return first, fbo.read(components=4)
    agree(run)
