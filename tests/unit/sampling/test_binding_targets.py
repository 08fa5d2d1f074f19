"""Which sampler type reads which texture, and what a draw says when they do not match; the fallback an
incomplete cube, array or 3D texture is read through (Mesa's 1x1 (0, 0, 0, 1), as for 2D); and that a shadow
sampler refuses what the emulator does not reproduce."""
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools.scene import program_pair
from tests.helpers import on_both

FULL_SCREEN = np.array([(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)], "f4")


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def plain(*, tex: sampler2D) -> vec4:
    return texture(tex, vec2(0.5, 0.5))


def cube(*, tex: samplerCube) -> vec4:
    return texture(tex, vec3(0.3, -0.2, 1.0))


def layers(*, tex: sampler2DArray) -> vec4:
    return texture(tex, vec3(0.5, 0.5, 1.0))


def volume(*, tex: sampler3D) -> vec4:
    return texture(tex, vec3(0.5, 0.5, 0.5))


def shadow(*, tex: sampler2DShadow) -> vec4:
    return vec4(texture(tex, vec3(0.5, 0.5, 0.5)))


def _draw(ctx, fragment, texture):
    fbo = ctx.simple_framebuffer((2, 2))
    fbo.use()
    program = program_pair(ctx, python=(vertex, fragment))
    program["tex"].value = 1
    if texture is not None:
        texture.use(1)
    ctx.vertex_array(program, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")]).render()
    return np.frombuffer(fbo.read(components=4), np.uint8)[:4]


@pytest.mark.parametrize("fragment, make, reader", [
    (plain, lambda ctx: ctx.texture_cube((2, 2), 4), "samplerCube"),
    (cube, lambda ctx: ctx.texture((2, 2), 4), "sampler2D"),
    (layers, lambda ctx: ctx.texture3d((2, 2, 2), 4), "sampler3D"),
    (volume, lambda ctx: ctx.texture_array((2, 2, 2), 4), "sampler2DArray"),
    (plain, lambda ctx: ctx.depth_texture((2, 2)), "sampler2DShadow"),
])
def test_a_texture_of_another_sampler_type_is_refused_naming_both(fragment, make, reader):
    ctx = pipeline.create_context()
    with pytest.raises(pipeline.Error, match=f"the texture on unit 1 .* is read by a {reader}$"):
        _draw(ctx, fragment, make(ctx))


def test_a_shadow_sampler_needs_a_compare_func_and_an_integer_cube_has_no_sampler():
    ctx = pipeline.create_context()
    depth = ctx.depth_texture((2, 2))
    depth.compare_func = ""
    with pytest.raises(pipeline.Error, match="without a compare_func\\) is read by a sampler2D"):
        _draw(ctx, shadow, depth)
    with pytest.raises(pipeline.Error, match="read by no sampler type the emulator has"):
        _draw(ctx, cube, ctx.texture_cube((2, 2), 4, dtype="i4"))
    with pytest.raises(pipeline.Error, match="missing: Mesa then compares with a fallback texture"):
        _draw(pipeline.create_context(), shadow, None)


@pytest.mark.gl
@pytest.mark.parametrize("fragment, make", [
    (cube, lambda ctx: ctx.texture_cube((4, 4), 4, np.full(6 * 64, 200, np.uint8).tobytes())),
    (layers, lambda ctx: ctx.texture_array((4, 4, 2), 4, np.full(2 * 64, 200, np.uint8).tobytes())),
    (volume, lambda ctx: ctx.texture3d((4, 4, 4), 4, np.full(4 * 64, 200, np.uint8).tobytes())),
])
def test_an_incomplete_texture_of_each_target_reads_the_fallback_texel(fragment, make):
    """GL 3.3 section 3.8.14: a mipmap filter without the mipmaps; Mesa samples its 1x1 (0, 0, 0, 1)."""
    def draw(ctx):
        texture = make(ctx)
        complete = list(_draw(ctx, fragment, texture))
        texture.filter = (pipeline.LINEAR_MIPMAP_LINEAR, pipeline.LINEAR)
        return complete, list(_draw(ctx, fragment, texture))

    emulated, expected = on_both(draw)
    assert emulated == expected == ([200, 200, 200, 200], [0, 0, 0, 255])


def test_sampling_a_texture_the_framebuffer_draws_into_is_refused():
    ctx = pipeline.create_context()
    target = ctx.texture((2, 2), 4)
    fbo = ctx.framebuffer(color_attachments=[target])
    fbo.use()
    program = ctx.program(vertex_shader=vertex, fragment_shader=plain)
    program["tex"].value = 3
    target.use(3)
    vao = ctx.vertex_array(program, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    with pytest.raises(pipeline.Error, match="uniform 'tex' reads the texture on unit 3, which the framebuffer "
                                             "being drawn has as an attachment: a feedback loop"):
        vao.render()
    ctx.simple_framebuffer((2, 2)).use()
    vao.render()                                   # drawn elsewhere, the texture is read as any other
