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


def test_ctx_fbo_is_a_record_and_draws_and_clears_go_to_the_framebuffer_bound():
    """moderngl's ctx.fbo is a plain attribute that use() sets: assigning it binds nothing, and ctx.clear(),
    ctx.viewport and render() keep to the framebuffer bound by the last use()."""
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        bound, other = ctx.simple_framebuffer((4, 4)), ctx.simple_framebuffer((4, 4))
        bound.use()
        ctx.fbo = other
        ctx.clear(0.2, 0.4, 0.6, 1.0)
        cleared = bound.read(components=4), other.read(components=4)
        ctx.viewport = (0, 0, 2, 2)
        vao.render()
        return ctx.fbo is other, bound.viewport, other.viewport, cleared, bound.read(components=4), other.read()
    agree(run)


def test_enable_only_disable_and_a_clear_under_rasterizer_discard():
    """Under RASTERIZER_DISCARD neither clear() nor render() writes (Mesa's glClear returns early), but the
    clear still sets GL's colour mask to the framebuffer's, as moderngl's clear() does before glClear."""
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        fbo = ctx.simple_framebuffer((4, 4))
        fbo.use()
        fbo.clear(0.1, 0.2, 0.3, 1.0)
        ctx.enable_only(moderngl.RASTERIZER_DISCARD | moderngl.DEPTH_TEST)
        fbo.color_mask = (True, False, True, True)
        fbo.clear(0.9, 0.9, 0.9, 1.0)
        vao.render()
        first = fbo.read(components=4)
        ctx.disable(moderngl.RASTERIZER_DISCARD)
        vao.render()                                   # drawn with the mask the discarded clear set
        second = fbo.read(components=4)
        ctx.enable_only(moderngl.NOTHING)
        return first, second
    agree(run)


def test_another_framebuffers_clear_leaves_its_depth_mask_colour_mask_and_scissor_set():
    """moderngl's clear() of a framebuffer that is not bound sets GL's depth mask, colour mask and (if enabled)
    scissor to its own and leaves them so: the next draw into the bound framebuffer uses them. A clear with a
    viewport of a framebuffer without scissor turns the scissor test off."""
    def run(ctx):
        vao, _ = triangle_vao(ctx)
        bound, other = ctx.simple_framebuffer((6, 4)), ctx.simple_framebuffer((6, 4))
        bound.use()
        bound.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        other.depth_mask = False
        other.color_mask = (False, True, True, True)
        other.scissor = (1, 1, 3, 2)
        other.clear(0.5, 0.5, 0.5, 1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        vao.render()                                  # scissored to other's box, no red, no depth written
        first = bound.read(components=4), bound.read(components=1, attachment=-1, dtype="f4")
        bound.scissor = (0, 0, 1, 1)
        third = ctx.simple_framebuffer((6, 4))
        third.clear(viewport=(0, 0, 2, 2))            # no scissor of its own: the test is off afterwards
        bound.depth_mask = True                       # bound: reaches GL at once
        ctx.depth_func = "<="
        vao2, _ = triangle_vao(ctx, colour=(0.25, 0.75, 1.0))
        vao2.render()
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        return first, bound.read(components=4), bound.read(components=1, attachment=-1, dtype="f4")
    agree(run)


def test_vertex_arrays_as_moderngl_makes_them():
    """A format of None is detected, skip_errors=True skips names the program lacks (and their bytes),
    vao.mode is render()'s default, vertices is counted when the vertex array is made (a later orphan() does
    not change it) and can be set, and simple_vertex_array detects the format."""
    def run(ctx):
        prog = library_program(ctx, "clip_space")
        fbo = ctx.simple_framebuffer((6, 6))
        fbo.use()
        rows = np.array([[-1, -1, 0, 1, 1, 0, 0, 7], [1, -1, 0, 1, 0, 1, 0, 7], [-1, 1, 0, 1, 0, 0, 1, 7]], "f4")
        ctx.vertex_array(prog, [(ctx.buffer(rows), "4f 3f 1f", "in_pos", "in_color", "in_not_there")],
                         skip_errors=True).render()
        frames = [fbo.read(components=4)]
        quad = np.array([[-1, -1, 0, 1, 1, 1, 0], [1, -1, 0, 1, 0, 1, 1], [-1, 1, 0, 1, 1, 0, 1],
                         [1, 1, 0, 1, 0.5, 0.5, 0.5]], "f4")
        vbo = ctx.buffer(quad[:3])
        vao = ctx.vertex_array(prog, [(vbo, None, "in_pos", "in_color")], mode=moderngl.TRIANGLE_STRIP)
        vbo.orphan(quad.nbytes)
        vbo.write(quad)
        fbo.clear()
        vao.render()                                  # 3 vertices: the count when it was made
        frames.append(fbo.read(components=4))
        vao.vertices = 4
        vao.render()
        frames.append(fbo.read(components=4))
        fbo.clear()
        ctx.simple_vertex_array(prog, vbo, "in_pos", "in_color").render(vertices=3, first=1)
        frames.append(fbo.read(components=4))
        return vao.vertices, vao.mode, frames
    agree(run)


def test_clear_samplers_gives_the_units_back_to_their_textures():
    def run(ctx):
        prog = library_program(ctx, "textured")
        prog["mvp"].write(np.identity(4, dtype="f4").tobytes())
        prog["uv_transform"].value = (1.0, 1.0, 0.0, 0.0)
        prog["tint"].value = (1.0, 1.0, 1.0, 1.0)
        texture = ctx.texture((2, 2), 4, bytes(range(0, 256, 16)))
        texture.filter = moderngl.LINEAR, moderngl.LINEAR
        texture.use(0)
        sampler = ctx.sampler(filter=(moderngl.NEAREST, moderngl.NEAREST))   # kept: moderngl's reference context
        sampler.use(0)                                   # (gc_mode 'auto') deletes, so unbinds, a dropped one
        quad = np.array([[-1, -1, 0, 0, 0], [1, -1, 0, 1, 0], [-1, 1, 0, 0, 1], [1, 1, 0, 1, 1]], "f4")
        vao = ctx.vertex_array(prog, [(ctx.buffer(quad), "3f 2f", "in_pos", "in_uv")])
        fbo = ctx.simple_framebuffer((8, 8))
        fbo.use()
        vao.render(moderngl.TRIANGLE_STRIP)
        nearest = fbo.read(components=4)
        ctx.clear_samplers()
        vao.render(moderngl.TRIANGLE_STRIP)
        return nearest, fbo.read(components=4)
    nearest, linear = agree(run)
    assert nearest != linear
