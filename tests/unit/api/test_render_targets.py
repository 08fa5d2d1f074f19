"""Framebuffers of any formats and several attachments: what moderngl's API gives back (color_mask forms,
dtypes) and the errors for what GL leaves undefined or the emulator does not draw yet."""
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *

SIZE = (4, 3)


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def one_output() -> vec4:
    return vec4(1.0, 0.5, 0.25, 1.0)


def int_output() -> ivec4:
    return ivec4(1, -2, 3, 4)


def two_outputs() -> {"f_color": vec4, "f_count": uvec2}:
    return vec4(0.5), uvec2(3, 4)


@pytest.fixture
def ctx():
    return pipeline.create_context()


def _draw(ctx, fbo, fragment):
    prog = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    fbo.use()
    triangle = np.array([-1, -1, 3, -1, -1, 3], "f4")
    ctx.vertex_array(prog, [(ctx.buffer(triangle.tobytes()), "2f", "in_pos")]).render()


def test_an_output_of_the_wrong_kind_is_refused(ctx):
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE, 4, dtype="u1")])
    with pytest.raises(pipeline.Error, match="output 'frag_color' is vec4, but colour attachment 0 is 4-component "
                                             "'u1' .GL_RGBA8UI.: it takes a uint output"):
        _draw(ctx, fbo, one_output)
    with pytest.raises(pipeline.Error, match="it takes a float output"):
        _draw(ctx, ctx.simple_framebuffer(SIZE), int_output)


def test_an_attachment_without_an_output_is_refused_unless_masked(ctx):
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE), ctx.renderbuffer(SIZE, 2, dtype="f4")])
    with pytest.raises(pipeline.Error, match="colour attachment 1 .* has no fragment shader output at location 1"):
        _draw(ctx, fbo, one_output)
    fbo.color_mask = [(True,) * 4, (False,) * 4]
    _draw(ctx, fbo, one_output)
    assert fbo.read(components=4) == bytes([255, 128, 64, 255]) * 12
    assert fbo.read(components=2, attachment=1, dtype="f4") == bytes(8 * 12)


def test_outputs_beyond_the_attachments_are_dropped(ctx):
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE)])
    _draw(ctx, fbo, two_outputs)
    assert fbo.read(components=1) == bytes([128]) * 12


def test_color_mask_is_one_tuple_or_one_per_attachment(ctx):
    single = ctx.simple_framebuffer(SIZE)
    single.color_mask = (True, False, 1, 0)
    assert single.color_mask == (True, False, True, False)
    several = ctx.framebuffer([ctx.renderbuffer(SIZE), ctx.texture(SIZE, 1, dtype="f4")])
    assert several.color_mask == ((True,) * 4, (True,) * 4)
    several.color_mask = [(False,) * 4]
    assert several.color_mask == ((False,) * 4, (True,) * 4)
    with pytest.raises(pipeline.Error, match="invalid color mask"):
        single.color_mask = (True, False)


def test_reading_across_integer_and_float_dtypes_is_refused(ctx):
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE, 4, dtype="i1"), ctx.renderbuffer(SIZE)])
    with pytest.raises(pipeline.Error, match="cannot be read as dtype 'f1' .GL_INVALID_OPERATION"):
        fbo.read(attachment=0)
    with pytest.raises(pipeline.Error, match="cannot be read as dtype 'u4'"):
        fbo.read(attachment=1, dtype="u4")


def test_framebuffer_attachments_are_checked(ctx):
    with pytest.raises(pipeline.Error, match="9 colour attachments, more than GL's 8"):
        ctx.framebuffer([ctx.renderbuffer(SIZE) for _ in range(9)])
    colour = ctx.renderbuffer(SIZE)
    with pytest.raises(pipeline.Error, match="attached twice"):
        ctx.framebuffer([colour, colour])
    with pytest.raises(pipeline.Error, match="colour attachment 0 must be a colour renderbuffer or a 2D texture"):
        ctx.framebuffer([ctx.texture_cube(SIZE[:1] * 2, 4)])
    fbo = ctx.framebuffer([colour])
    with pytest.raises(AttributeError):
        fbo.size = (1, 1)
