"""Multisampled objects as moderngl makes and refuses them (notes/llvmpipe-msaa.md section 1), and
copy_framebuffer's blits into and out of them and under a scissor, against llvmpipe."""
import moderngl
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools import reference
from tests.helpers import on_both

SIZE = (9, 7)


def _outcome(call):
    try:
        return call()
    except (pipeline.Error, moderngl.Error) as error:
        return f"error: {error}"


@pytest.mark.gl
def test_sample_counts_are_checked_and_reported_as_moderngl_does():
    def counts(ctx):
        return [_outcome(lambda: make(n).samples) for n in (0, 1, 2, 3, 4, 8, 16)
                for make in (lambda n: ctx.renderbuffer(SIZE, samples=n), lambda n: ctx.depth_renderbuffer(SIZE, n),
                             lambda n: ctx.texture(SIZE, 4, samples=n), lambda n: ctx.depth_texture(SIZE, samples=n))]
    emulated, expected = on_both(counts)
    assert emulated == expected
    ctx = pipeline.create_context()
    assert (ctx.max_samples, ctx.max_integer_samples) == (4, 4)


@pytest.mark.gl
def test_framebuffers_of_mixed_sample_counts_are_refused():
    def mixed(ctx):
        return [_outcome(lambda: ctx.framebuffer([ctx.renderbuffer(SIZE, samples=2)],
                                                 ctx.depth_renderbuffer(SIZE, samples=4)) and "made"),
                _outcome(lambda: ctx.framebuffer([ctx.renderbuffer(SIZE, samples=4), ctx.renderbuffer(SIZE)]) and "made"),
                _outcome(lambda: ctx.framebuffer([ctx.renderbuffer(SIZE, samples=1)],
                                                 ctx.depth_renderbuffer(SIZE, samples=1)).samples)]
    emulated, expected = on_both(mixed)
    assert [e.startswith("error") for e in map(str, emulated)] == [e.startswith("error") for e in map(str, expected)]
    assert "invalid depth attachment" in emulated[0] and "invalid color attachment" in emulated[1]
    assert emulated[2] == expected[2] == 1


@pytest.mark.gl
def test_multisampled_textures_are_not_written_read_or_copied_into_as_in_moderngl():
    def refused(ctx):
        texture = ctx.texture(SIZE, 4, samples=4)
        source = ctx.framebuffer([texture])
        return [_outcome(lambda: ctx.texture(SIZE, 4, bytes(SIZE[0] * SIZE[1] * 4), samples=4)),
                _outcome(lambda: texture.write(bytes(SIZE[0] * SIZE[1] * 4))),
                _outcome(lambda: texture.read()),
                _outcome(lambda: ctx.copy_framebuffer(texture, ctx.framebuffer([ctx.renderbuffer(SIZE)]))),
                _outcome(lambda: ctx.copy_framebuffer(ctx.texture(SIZE, 4), source))]
    emulated, expected = on_both(refused)
    assert emulated == expected


def test_reading_a_multisampled_framebuffer_is_refused():
    """moderngl's read() returns uninitialised bytes there (glReadPixels fails): the emulator says so."""
    ctx = pipeline.create_context()
    fbo = ctx.simple_framebuffer(SIZE, samples=4)
    with pytest.raises(pipeline.Error, match="multisampled framebuffer cannot be read.*copy_framebuffer"):
        fbo.read()


def vertex(in_pos: vec2) -> {"v_uv": vec2}:
    return vec4(in_pos, 0.0, 1.0), in_pos


def sampling(v_uv: vec2, *, image: sampler2D) -> vec4:
    return texture(image, v_uv)


def test_what_llvmpipe_draws_by_other_rules_into_4x_is_refused():
    """Points and lines with GL_MULTISAMPLE on (rectangular lines, shifted planes: not emulated), and a 4x
    texture read through a sampler2D (GLSL reads one through a sampler2DMS, by texelFetch)."""
    ctx = pipeline.create_context()
    fbo = ctx.simple_framebuffer(SIZE, samples=4)
    fbo.use()
    prog = ctx.program(vertex_shader=vertex, fragment_shader=sampling)
    vao = ctx.vertex_array(prog, [(ctx.buffer(np.array([-1, -1, 1, -1, 0, 1], "f4").tobytes()), "2f", "in_pos")])
    for mode, what in ((moderngl.POINTS, "points"), (moderngl.LINE_STRIP, "lines")):
        with pytest.raises(pipeline.Error, match=f"{what} into a multisampled framebuffer with ctx.multisample on"):
            vao.render(mode)
    ctx.multisample = False
    ctx.texture(SIZE, 4, samples=4).use(0)
    with pytest.raises(pipeline.Error, match="a sampler2D, but the texture on unit 0 .a multisampled 2D texture of "
                                             "dtype 'f1'. is read by a sampler2DMS"):
        vao.render()


def _blits(ctx):
    """A 1x framebuffer blitted under a scissor (the blitter's path: depth round-tripped), into 4x and back."""
    rng = np.random.default_rng(3)
    colour, depth = ctx.texture(SIZE, 4), ctx.depth_texture(SIZE)
    colour.write(rng.integers(0, 256, (SIZE[1], SIZE[0], 4), np.uint8).tobytes())
    depth.write(rng.uniform(0, 1, (SIZE[1], SIZE[0])).astype("f4").tobytes())
    source = ctx.framebuffer([colour], depth)

    def framebuffer(samples):
        return ctx.framebuffer([ctx.renderbuffer(SIZE, 4, samples=samples)], ctx.depth_renderbuffer(SIZE, samples))

    scissored, multisampled, back = framebuffer(0), framebuffer(4), framebuffer(0)
    scissored.use()
    scissored.clear(0.5, 0.5, 0.5, 0.5, depth=0.25)
    scissored.scissor = (2, 1, 5, 4)
    scissored.use()                       # the scissor test on, as GL's state for the blit
    ctx.copy_framebuffer(scissored, source)
    scissored.scissor = None
    scissored.use()
    ctx.copy_framebuffer(multisampled, source)
    ctx.copy_framebuffer(back, multisampled)
    return [f.read(components=c, attachment=a, dtype=d) for f in (scissored, back)
            for c, a, d in ((4, 0, "f1"), (1, -1, "f4"))]


@pytest.mark.gl
def test_blits_under_a_scissor_and_through_4x_as_llvmpipe():
    emulated, expected = on_both(_blits)
    assert emulated == expected
