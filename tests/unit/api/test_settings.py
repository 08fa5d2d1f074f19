"""No moderngl setting is accepted and ignored: settings take moderngl's values (anything else raises an Error
naming the setting), blend factors and equations are GL's, and an attribute moderngl's objects do not have is a
typo (AttributeError)."""
import numpy as np
import pytest

import pipeline
from pipeline.api import constants
from pipeline.glsl import vec3, vec4


@pytest.fixture
def ctx():
    ctx = pipeline.create_context()
    ctx.simple_framebuffer((4, 4)).use()
    return ctx


def test_provoking_vertex_and_depth_clamp_take_moderngls_values(ctx):
    assert ctx.provoking_vertex == constants.LAST_VERTEX_CONVENTION and ctx.depth_clamp_range is None
    ctx.provoking_vertex = constants.FIRST_VERTEX_CONVENTION
    assert ctx.provoking_vertex == constants.FIRST_VERTEX_CONVENTION
    with pytest.raises(pipeline.Error, match="provoking_vertex must be FIRST_VERTEX_CONVENTION or"):
        ctx.provoking_vertex = 1
    ctx.depth_clamp_range = (0.25, 0.75)
    assert ctx.depth_clamp_range == (0.25, 0.75)
    with pytest.raises(pipeline.Error, match="depth_clamp_range: give None or"):
        ctx.depth_clamp_range = 0.5


def test_blend_state_takes_gl_factors_and_equations_and_unknown_flags_are_refused(ctx):
    ctx.blend_func = constants.SRC_ALPHA, constants.ONE_MINUS_SRC_ALPHA
    assert ctx.blend_func == (constants.SRC_ALPHA, constants.ONE_MINUS_SRC_ALPHA) * 2
    ctx.blend_equation = constants.FUNC_ADD, constants.MAX
    assert ctx.blend_equation == (constants.FUNC_ADD, constants.MAX)
    with pytest.raises(pipeline.Error, match="ctx.blend_func: give 2 or 4 of GL's blend factors"):
        ctx.blend_func = constants.SRC_ALPHA, 12345
    with pytest.raises(pipeline.Error, match="ctx.blend_func: give 2 or 4"):
        ctx.blend_func = (constants.ONE,) * 3
    with pytest.raises(pipeline.Error, match="ctx.blend_equation: give 1 or 2 of FUNC_ADD"):
        ctx.blend_equation = constants.ONE
    with pytest.raises(pipeline.Error, match="unknown flag bits 0x40"):
        ctx.enable(64)
    ctx.enable(constants.BLEND | constants.DEPTH_TEST | constants.PROGRAM_POINT_SIZE)


def test_a_misspelled_attribute_raises(ctx):
    with pytest.raises(AttributeError, match="'Context' object has no attribute 'wirefame'"):
        ctx.wirefame = True
    with pytest.raises(AttributeError, match="'Framebuffer' object has no attribute 'viewpor'"):
        ctx.fbo.viewpor = (0, 0, 1, 1)
    ctx.extra = {"mine": 1}
    ctx.fbo.extra = "also mine"


def test_the_scissor_is_moderngls(ctx):
    """fbo.scissor reads the whole framebuffer until set; None turns the test off and reads it again; a
    negative size is GL's GL_INVALID_VALUE."""
    assert ctx.scissor == ctx.fbo.scissor == (0, 0, 4, 4)
    ctx.scissor = (1, 2, 3, 9)
    assert ctx.fbo.scissor == (1, 2, 3, 9) and ctx._scissor_box == (1, 2, 3, 9)
    ctx.fbo.scissor = None
    assert ctx.fbo.scissor == (0, 0, 4, 4) and ctx._scissor_box is None
    with pytest.raises(pipeline.Error, match="negative size"):
        ctx.scissor = (0, 0, -1, 2)


def vertex(in_pos: vec3) -> {}:
    return vec4(in_pos, 1.0)


def fragment() -> vec4:
    return vec4(1.0)


def test_every_object_refuses_an_attribute_moderngl_lacks(ctx):
    program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    buffer = ctx.buffer(np.zeros(9, "f4").tobytes())
    objects = [program, buffer, ctx.vertex_array(program, [(buffer, "3f", "in_pos")]), ctx.renderbuffer((2, 2)),
               ctx.texture((2, 2), 4), ctx.texture_cube((2, 2), 4), ctx.texture_array((2, 2, 2), 4),
               ctx.texture3d((2, 2, 2), 4), ctx.depth_texture((2, 2)), ctx.sampler()]
    for thing in objects:
        thing.extra = "user data"
        with pytest.raises(AttributeError, match=f"'{type(thing).__name__}' object has no attribute 'fliter'"):
            thing.fliter = 1
