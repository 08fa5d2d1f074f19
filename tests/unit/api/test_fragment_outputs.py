"""A fragment shader may return a float, vec2 or vec3 (GLSL's `out vec3 f_color;`, common in moderngl's
examples): llvmpipe writes the components it lacks as 0 (alpha too); compared with moderngl, compiled and in
debug mode, with a quad-lockstep shader among them."""
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools.scene import program_pair
from tests.helpers import on_both

FULL_SCREEN = np.array([(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)], "f4")


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def rgb(gl_FragCoord: vec4) -> vec3:
    return vec3(0.2, 0.4, gl_FragCoord.x * 0.1)


def red_green(gl_FragCoord: vec4) -> vec2:
    if gl_FragCoord.x > 1.0:
        return vec2(0.2, 0.4)
    return vec2(dFdx(gl_FragCoord.x) * 0.3, 0.7)


def red(gl_FragCoord: vec4) -> float:
    return 0.25


def _draw_all(ctx):
    frames = []
    for fragment in (rgb, red_green, red):
        fbo = ctx.simple_framebuffer((4, 2))
        fbo.use()
        fbo.clear(0.5, 0.5, 0.5, 0.5)
        program = program_pair(ctx, python=(vertex, fragment))
        ctx.vertex_array(program, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")]).render()
        frames.append(fbo.read(components=4))
    return frames


@pytest.mark.gl
def test_missing_components_are_written_as_zero_as_llvmpipe_writes_them():
    emulated, expected = on_both(_draw_all)
    assert emulated == expected
    assert emulated == _draw_all(pipeline.create_context(debug=True))
    assert emulated[2][:4] == bytes([64, 0, 0, 0])


def test_a_colour_that_is_not_a_float_vector_is_refused():
    def matrix() -> mat3:
        return mat3(1.0)

    with pytest.raises(pipeline.ShaderCompileError, match="a fragment shader returns its colour: annotate it -> vec4"):
        pipeline.create_context().program(vertex_shader=vertex, fragment_shader=matrix)

    def wrong() -> vec3:
        return vec4(1.0)

    with pytest.raises(pipeline.ShaderCompileError, match="returns vec4: a fragment shader returns the colour, a vec3"):
        pipeline.create_context().program(vertex_shader=vertex, fragment_shader=wrong)
