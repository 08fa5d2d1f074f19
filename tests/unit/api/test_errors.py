"""Bad use of the API gets a pipeline.Error that names the problem; nothing crashes or writes garbage."""
import numpy as np
import pytest

import pipeline
import shaders.color as color


@pytest.fixture
def ctx():
    return pipeline.create_context()


@pytest.fixture
def prog(ctx):
    return ctx.program(vertex_shader=color.vertex, fragment_shader=color.fragment)


def triangle_buffer(ctx, n=3):
    return ctx.buffer(np.zeros((n, 6), "f4"))


def test_attribute_without_buffer(ctx, prog):
    vbo = ctx.buffer(np.zeros((3, 3), "f4"))
    with pytest.raises(pipeline.Error, match="in_color"):
        ctx.vertex_array(prog, [(vbo, "3f", "in_pos")])


def test_buffer_for_unknown_attribute(ctx, prog):
    with pytest.raises(pipeline.Error, match="in_normal"):
        ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f 3f", "in_pos", "in_color", "in_normal")])


def test_format_does_not_divide_buffer(ctx, prog):
    vbo = ctx.buffer(np.zeros(17, "f4"))
    with pytest.raises(pipeline.Error, match="not a whole number"):
        ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")])


def test_format_names_count_mismatch(ctx, prog):
    with pytest.raises(pipeline.Error, match="2 attributes but 1 names"):
        ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos")])


def test_bad_format_string(ctx, prog):
    with pytest.raises(pipeline.Error, match="3q"):
        ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3q", "in_pos", "in_color")])


def test_index_outside_vertex_buffer(ctx, prog):
    ibo = ctx.buffer(np.array([0, 1, 3, 0, 2, 1], "i4"))
    vao = ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")], index_buffer=ibo)
    fbo = ctx.simple_framebuffer((4, 4))
    fbo.use()
    with pytest.raises(pipeline.Error, match="index buffer entry 2 is 3, but attribute 'in_pos''s buffer .* holds "
                                             "only 3 vertices"):
        vao.render()
    with pytest.raises(pipeline.Error, match="index buffer entry 2 is 3"):   # entries counted from the buffer's start
        vao.render(vertices=3, first=1)


def test_primitive_restart_applies_to_four_byte_indices_in_single_instance_draws(ctx, prog):
    """0xFFFFFFFF restarts (tests/scenes/primitive_restart.py); a 2-byte 0xFFFF is an index like another, here
    past the buffer, and an entry after a restart is still named by its place in the buffer."""
    fbo = ctx.simple_framebuffer((4, 4))
    fbo.use()
    vertices = [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")]
    restarted = ctx.vertex_array(prog, vertices, index_buffer=ctx.buffer(np.array([0, 1, 2, 0xFFFFFFFF, 2, 1, 5],
                                                                                  "u4")))
    with pytest.raises(pipeline.Error, match="index buffer entry 6 is 5"):
        restarted.render()
    restarted.render(vertices=6)
    with pytest.raises(pipeline.Error, match="primitive restart .* 2 instances"):
        restarted.render(vertices=6, instances=2)
    short = ctx.vertex_array(prog, vertices, index_buffer=ctx.buffer(np.array([0, 1, 0xFFFF], "u2")),
                             index_element_size=2)
    with pytest.raises(pipeline.Error, match="index buffer entry 2 is 65535"):
        short.render()


def test_too_many_vertices(ctx, prog):
    vao = ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")])
    ctx.simple_framebuffer((4, 4)).use()
    with pytest.raises(pipeline.Error, match="holds only 3"):
        vao.render(vertices=6)
    with pytest.raises(pipeline.Error, match="index buffer|holds only 3"):
        vao.render(vertices=3, first=1)


def test_missing_uniform(prog):
    with pytest.raises(KeyError, match="light_dir"):
        prog["light_dir"]


def test_uniform_wrong_size(prog):
    with pytest.raises(pipeline.Error, match="64 bytes, got 48"):
        prog["mvp"].write(np.zeros(12, "f4").tobytes())
    with pytest.raises(pipeline.Error, match="16 values"):
        prog["mvp"].value = (1.0, 2.0)


def test_uniform_value_round_trip(prog):
    prog["mvp"].value = tuple(range(16))
    assert prog["mvp"].value == tuple(float(v) for v in range(16))


def test_framebuffer_attachment_sizes_differ(ctx):
    with pytest.raises(pipeline.Error, match="sizes differ"):
        ctx.framebuffer(color_attachments=[ctx.renderbuffer((8, 8))], depth_attachment=ctx.depth_renderbuffer((8, 9)))


def test_render_without_framebuffer(ctx, prog):
    vao = ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")])
    with pytest.raises(pipeline.Error, match="no framebuffer"):
        vao.render()


def test_depth_func_names(ctx):
    with pytest.raises(pipeline.Error, match="depth_func"):
        ctx.depth_func = "<<"


def test_failed_draw_leaves_framebuffer_unchanged(ctx, prog):
    fbo = ctx.simple_framebuffer((4, 4))
    fbo.use()
    fbo.clear(0.25, 0.5, 0.75, 1.0)
    before = fbo.read(components=4)
    ibo = ctx.buffer(np.array([0, 1, 7], "i4"))
    vao = ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")], index_buffer=ibo)
    with pytest.raises(pipeline.Error):
        vao.render()
    assert fbo.read(components=4) == before


def test_vertex_array_short_form_detects_the_format(ctx, prog):
    vao = ctx.vertex_array(prog, triangle_buffer(ctx), "in_pos", "in_color")
    assert vao.vertices == 3
    assert vao._bindings["in_color"].field.offset == 12


def test_empty_buffer_and_zero_sized_framebuffer(ctx):
    # as moderngl: an empty buffer is refused; a 0x0 renderbuffer exists but makes no framebuffer
    with pytest.raises(pipeline.Error, match="cannot be empty"):
        ctx.buffer(b"")
    with pytest.raises(pipeline.Error, match="missing data or reserve"):
        ctx.buffer()
    empty = ctx.renderbuffer((0, 0))
    with pytest.raises(pipeline.Error, match="incomplete"):
        ctx.framebuffer(color_attachments=[empty])


def test_zero_instances_and_vertices_draw_nothing(ctx, prog):
    vao = ctx.vertex_array(prog, [(triangle_buffer(ctx), "3f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer((4, 4))
    fbo.use()
    fbo.clear(0.5, 0.5, 0.5, 1.0)
    before = fbo.read(components=4)
    vao.render(instances=0)
    vao.render(vertices=0)
    vao.render(vertices=2)  # less than one triangle
    assert fbo.read(components=4) == before
