"""Colour attachments of every moderngl format, several at once, against llvmpipe bit for bit
(notes/llvmpipe-render-targets.md): each output converted by its attachment's format (unorm8, half rounded
toward zero, float32 bits, integers saturated), a colour mask per attachment, clears of every format (full
and scissored), blending into RGBA8 and RGBA32F side by side, and fbo.read's conversions between dtypes."""
import moderngl
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools import reference
from pipeline.tools.scene import program_pair
from tests.helpers import on_both

SIZE = (37, 29)


def vertex(in_pos: vec3, in_color: vec4) -> {"v_color": vec4}:
    return vec4(in_pos, 1.0), in_color


def fragment(v_color: vec4, *, scale: float) -> {"f_color": vec4, "f_hdr": vec4, "f_mask": float, "f_half": vec3,
                                                 "f_id": ivec2, "f_count": uvec4}:
    return (v_color, v_color * scale - 10.0, v_color.x * 1.5 - 0.2, v_color.xyz * 90000.0 - 3.0,
            ivec2(int(v_color.x * 70000.0) - 30000, int(v_color.y * 300.0) - 100),
            uvec4(uint(v_color.x * 400.0), uint(v_color.y * 70000.0), uint(v_color.z * 5e9), 7))


# (renderbuffer or texture, components, dtype) of attachment i, which output i is written to
FORMATS = [("renderbuffer", 4, "f1"), ("texture", 4, "f4"), ("renderbuffer", 1, "f1"), ("renderbuffer", 3, "f2"),
           ("texture", 2, "i2"), ("renderbuffer", 4, "u1")]


def _attachments(ctx, formats):
    return [ctx.renderbuffer(SIZE, c, dtype=d) if kind == "renderbuffer" else ctx.texture(SIZE, c, dtype=d)
            for kind, c, d in formats]


def _triangles(ctx, prog, seed, count=40):
    rng = np.random.default_rng(seed)
    rows = np.concatenate([rng.uniform(-1, 1, (3 * count, 3)), rng.uniform(-0.2, 1.2, (3 * count, 4))], axis=1)
    ctx.vertex_array(prog, [(ctx.buffer(rows.astype("f4").tobytes()), "3f 4f", "in_pos", "in_color")]).render()


def _mixed_formats(ctx):
    fbo = ctx.framebuffer(_attachments(ctx, FORMATS), ctx.depth_renderbuffer(SIZE))
    fbo.use()
    fbo.clear(0.25, -2.0, 70000.0, 1.0)
    fbo.scissor = (3, 4, 20, 11)
    fbo.clear(float("inf"), 1e-6, -0.5, 300.0)        # scissored: every format's own conversion again
    fbo.scissor = None
    fbo.color_mask = [(True, False, True, True), (False, True, True, False), (True,) * 4, (True, True, False, True),
                      (False, True, True, True), (True, True, True, False)]
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    prog["scale"].value = 40.0
    _triangles(ctx, prog, 3)
    prog["scale"].value = float("inf")                    # inf, inf - 10 and NaN (inf * 0)
    _triangles(ctx, prog, 4, 10)
    ctx.disable(moderngl.DEPTH_TEST)
    return [fbo.read(components=c, attachment=i, dtype=d) for i, (_, c, d) in enumerate(FORMATS)]


@pytest.mark.gl
@pytest.mark.changes_llvmpipe_history
def test_mixed_formats_as_llvmpipe_writes_them():
    emulated, expected = on_both(_mixed_formats)
    for (kind, components, dtype), ours, theirs in zip(FORMATS, emulated, expected):
        assert ours == theirs, f"{components}-component {dtype!r} {kind}"


@pytest.mark.gl
@pytest.mark.changes_llvmpipe_history
def test_mixed_formats_in_debug_mode():
    emulated = _mixed_formats(pipeline.create_context(debug=True))
    ctx = reference.create_context()
    reference.reset_state(ctx)
    with ctx:
        expected = _mixed_formats(ctx)
    assert emulated == expected


def blended_fragment(v_color: vec4, *, scale: float) -> {"f_color": vec4, "f_hdr": vec4, "f_id": ivec2}:
    return v_color, v_color * scale - 1.0, ivec2(int(v_color.x * 400.0) - 200, 3)


BLENDS = [(moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA), (moderngl.ONE, moderngl.ONE),
          (moderngl.SRC_ALPHA, moderngl.SRC_ALPHA), (moderngl.DST_COLOR, moderngl.ZERO, moderngl.ONE, moderngl.ONE),
          (moderngl.ONE_MINUS_DST_ALPHA, moderngl.SRC_COLOR, moderngl.ZERO, moderngl.ZERO)]
EQUATIONS = [moderngl.FUNC_ADD, moderngl.FUNC_SUBTRACT, moderngl.FUNC_REVERSE_SUBTRACT, moderngl.MIN, moderngl.MAX,
             (moderngl.FUNC_ADD, moderngl.MAX), (moderngl.FUNC_SUBTRACT, moderngl.MIN),
             (moderngl.MIN, moderngl.FUNC_REVERSE_SUBTRACT)]   # MIN/MAX make their part's factors ONE


def _blended(ctx):
    formats = [("renderbuffer", 4, "f1"), ("texture", 4, "f4"), ("renderbuffer", 2, "i1")]
    fbo = ctx.framebuffer(_attachments(ctx, formats))
    fbo.use()
    fbo.clear(0.5, 0.25, -3.0, 0.75)
    prog = program_pair(ctx, python=(vertex, blended_fragment))
    prog["scale"].value = 3.0
    ctx.enable(moderngl.BLEND)
    results = []
    for k, (factors, equation) in enumerate(zip(BLENDS * 3 + [(moderngl.ZERO, moderngl.ZERO)] * 3, EQUATIONS * 2)):
        ctx.blend_func, ctx.blend_equation = factors, equation
        _triangles(ctx, prog, 10 + k, 12)
    ctx.disable(moderngl.BLEND)
    ctx.blend_func, ctx.blend_equation = moderngl.DEFAULT_BLENDING, moderngl.FUNC_ADD
    return [fbo.read(components=c, attachment=i, dtype=d) for i, (_, c, d) in enumerate(formats)]


@pytest.mark.gl
def test_blending_into_rgba8_and_rgba32f_side_by_side():
    """Each attachment blends by its own format's rules (8-bit for RGBA8, float32 for RGBA32F); the integer
    one ignores blending."""
    emulated, expected = on_both(_blended)
    assert emulated == expected


def every_float_fragment(v_color: vec4, *, scale: float) -> {"f_r8": vec4, "f_rg8": vec4, "f_rgb8": vec4,
                                                             "f_rgba16f": vec4, "f_r16f": vec4, "f_rgb16f": vec4,
                                                             "f_r32f": vec4, "f_tiny": vec4}:
    hdr = v_color * scale - 1.0
    return v_color, v_color, v_color, hdr, hdr, hdr, hdr, v_color * 1e-38 - 5e-39


FLOAT_FORMATS = [("renderbuffer", 1, "f1"), ("texture", 2, "f1"), ("renderbuffer", 3, "f1"), ("texture", 4, "f2"),
                 ("renderbuffer", 1, "f2"), ("renderbuffer", 3, "f2"), ("texture", 1, "f4"), ("renderbuffer", 4, "f2")]
# complementary pairs (one-component shortcuts), the destination-alpha factors a format without alpha rewrites,
# SRC_ALPHA_SATURATE and the constant colour (GL's enums: moderngl has no names for them)
SRC_ALPHA_SATURATE, CONSTANT_COLOR, ONE_MINUS_CONSTANT_COLOR = 0x0308, 0x8001, 0x8002
COMPLEMENTARY = [(moderngl.ONE, moderngl.ZERO), (moderngl.ZERO, moderngl.ONE),
                 (moderngl.ONE_MINUS_SRC_ALPHA, moderngl.SRC_ALPHA), (moderngl.ONE_MINUS_DST_COLOR, moderngl.DST_COLOR),
                 (moderngl.DST_ALPHA, moderngl.ONE_MINUS_DST_ALPHA), (SRC_ALPHA_SATURATE, moderngl.ONE),
                 (CONSTANT_COLOR, ONE_MINUS_CONSTANT_COLOR),
                 (moderngl.SRC_COLOR, moderngl.ONE_MINUS_SRC_COLOR, moderngl.ONE_MINUS_DST_ALPHA, moderngl.DST_ALPHA)]


def _blended_every_float_format(ctx):
    fbo = ctx.framebuffer(_attachments(ctx, FLOAT_FORMATS))
    fbo.use()
    fbo.clear(0.5, 0.25, -3.0, 0.75)
    prog = program_pair(ctx, python=(vertex, every_float_fragment))
    prog["scale"].value = 3.0
    ctx.enable(moderngl.BLEND)
    pairs = BLENDS + COMPLEMENTARY
    for k, (factors, equation) in enumerate(zip(pairs * 3, EQUATIONS * 5)):
        ctx.blend_func, ctx.blend_equation = factors, equation
        _triangles(ctx, prog, 50 + k, 8)
    prog["scale"].value = float("inf")      # infinities and NaNs: a real multiply by 0 or 1 shows
    for k, factors in enumerate(pairs):
        ctx.blend_func, ctx.blend_equation = factors, EQUATIONS[k % 3]
        _triangles(ctx, prog, 90 + k, 2)
    ctx.disable(moderngl.BLEND)
    ctx.blend_func, ctx.blend_equation = moderngl.DEFAULT_BLENDING, moderngl.FUNC_ADD
    return [fbo.read(components=c, attachment=i, dtype=d) for i, (_, c, d) in enumerate(FLOAT_FORMATS)]


@pytest.mark.gl
def test_blending_into_every_float_format():
    """Formats without alpha (the destination alpha taken as one, one component's shortcuts), half floats
    (float32 with denormals kept, rounded toward zero), as llvmpipe blends them."""
    emulated, expected = on_both(_blended_every_float_format)
    for (kind, components, dtype), ours, theirs in zip(FLOAT_FORMATS, emulated, expected):
        assert ours == theirs, f"{components}-component {dtype!r} {kind}"


def position_only(in_pos: vec3) -> {}:
    return vec4(in_pos, 1.0)


def tiny_fragment(*, tiny: vec4) -> {"f_rgba16f": vec4, "f_r16f": vec4, "f_rgba32f": vec4}:
    return tiny, tiny, tiny       # as given: arithmetic here would flush a denormal to zero


def _blended_denormals(ctx):
    formats = [("renderbuffer", 4, "f2"), ("renderbuffer", 1, "f2"), ("renderbuffer", 4, "f4")]
    fbo = ctx.framebuffer(_attachments(ctx, formats))
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    prog = program_pair(ctx, python=(position_only, tiny_fragment))
    ctx.enable(moderngl.BLEND)
    rng = np.random.default_rng(7)
    for k in range(24):
        ctx.blend_func = [(moderngl.ONE, moderngl.ONE), (moderngl.ONE, moderngl.ZERO), (moderngl.ZERO, moderngl.ONE),
                          (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)][k % 4]
        prog["tiny"].value = tuple(rng.choice([-1, 1], 4) * rng.uniform(1e-45, 1.1e-38, 4))   # denormals
        positions = rng.uniform(-1, 1, (9, 3)).astype("f4")
        ctx.vertex_array(prog, [(ctx.buffer(positions.tobytes()), "3f", "in_pos")]).render()
    ctx.disable(moderngl.BLEND)
    ctx.blend_func = moderngl.DEFAULT_BLENDING
    return [fbo.read(components=c, attachment=i, dtype=d) for i, (_, c, d) in enumerate(formats)]


@pytest.mark.gl
def test_half_floats_blend_with_denormals_kept():
    """Tiny sums keep their sign into a half's zero: llvmpipe turns DAZ and FTZ off for half-float targets, and
    leaves them on for float32 ones."""
    emulated, expected = on_both(_blended_denormals)
    assert emulated == expected


def read_fragment(v_color: vec4, *, scale: float) -> {"f_color": vec4, "f_hdr": vec4, "f_half": vec4,
                                                      "f_pair": vec2}:
    return v_color, v_color * scale - 1.0, v_color * 3.0 - 1.0, v_color.xy * 7.0


READS = [("f1", 4, "f4", False), ("f1", 2, "f4", False), ("f1", 4, "f2", False), ("f4", 4, "f1", False),
         ("f4", 4, "f2", False), ("f4", 3, "f4", True), ("f2", 4, "f4", False), ("f2", 4, "f2", True),
         ("f2", 4, "f1", False), ("f4", 1, "f4", False)]


def _read_back(ctx):
    """Float formats read as other dtypes (and clamped); components the format lacks read as (0, 0, 1)."""
    formats = [("texture", 4, "f1"), ("renderbuffer", 4, "f4"), ("renderbuffer", 4, "f2"), ("renderbuffer", 2, "f4")]
    fbo = ctx.framebuffer(_attachments(ctx, formats))
    fbo.use()
    prog = program_pair(ctx, python=(vertex, read_fragment))
    prog["scale"].value = 1e5
    fbo.clear(0.0, 0.5, 1.0, 0.2)
    _triangles(ctx, prog, 20)
    out = []
    for stored, components, dtype, clamp in READS:
        attachment = {"f1": 0, "f4": 1, "f2": 2}[stored]
        out.append(fbo.read(components=components, attachment=attachment, dtype=dtype, clamp=clamp))
    out.append(fbo.read(components=4, attachment=3, dtype="f4"))
    return out


@pytest.mark.gl
def test_read_converts_between_dtypes_as_mesa():
    emulated, expected = on_both(_read_back)
    for case, ours, theirs in zip(READS + [("RG32F", 4, "f4", False)], emulated, expected):
        assert ours == theirs, case


def _integer_reads(ctx):
    formats = [("renderbuffer", 4, "i4"), ("renderbuffer", 4, "u4"), ("renderbuffer", 3, "u1")]
    fbo = ctx.framebuffer(_attachments(ctx, formats))
    fbo.use()
    prog = program_pair(ctx, python=(vertex, integer_fragment))
    _triangles(ctx, prog, 30)
    return [fbo.read(components=4, attachment=i, dtype=d) for i in range(3) for d in ("u2", "i4", "u1", "i1")]


def integer_fragment(v_color: vec4) -> {"f_signed": ivec4, "f_unsigned": uvec4, "f_small": uvec3}:
    return (ivec4(int(v_color.x * 2e5) - 90000, int(v_color.y * 3e9) - 1500000000, -5, 200),
            uvec4(uint(v_color.x * 4e9), uint(v_color.y * 70000.0), 255, 0xFFFFFFFF),
            uvec3(uint(v_color.z * 300.0), 5, 9))


@pytest.mark.gl
def test_integer_formats_read_as_other_integer_dtypes_saturate():
    emulated, expected = on_both(_integer_reads)
    assert emulated == expected


COPIES = [((4, "f1"), (3, "f1")), ((4, "f4"), (4, "f1")), ((2, "f1"), (4, "f2")),
          ((3, "f2"), (4, "f4")), ((4, "f4"), (2, "f2")), ((4, "u1"), (2, "u1")), ((4, "u4"), (3, "u2")),
          ((2, "i2"), (4, "i1"))]


def copy_fragment(v_color: vec4) -> {"f_b": vec4, "f_c": vec4, "f_d": vec4, "f_e": vec4,
                                     "f_f": vec4, "f_g": uvec4, "f_h": uvec4, "f_i": ivec4}:
    hdr = v_color * 90000.0 - 30.0
    unsigned = uvec4(uint(v_color.x * 4e9), uint(v_color.y * 7e4), uint(v_color.z * 300.0), 9)
    signed = ivec4(int(v_color.x * 7e4) - 30000, int(v_color.y * 300.0) - 150, -7, 5)
    return v_color, hdr, v_color, hdr, hdr, unsigned, unsigned, signed


def _copies(ctx):
    """copy_framebuffer between framebuffers of different sizes (the lower-left region both have), each
    attachment into one of another format, and the depth; then into an 'f1' texture."""
    source = ctx.framebuffer(_attachments(ctx, [("renderbuffer", *a) for a, _ in COPIES]),
                             ctx.depth_renderbuffer(SIZE))
    source.use()
    source.clear(0.5, 0.25, 0.75, 1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    _triangles(ctx, program_pair(ctx, python=(vertex, copy_fragment)), 40)
    ctx.disable(moderngl.DEPTH_TEST)
    size = (SIZE[0] - 5, SIZE[1] + 3)
    target = ctx.framebuffer([ctx.renderbuffer(size, c, dtype=d) for _, (c, d) in COPIES], ctx.depth_renderbuffer(size))
    ctx.copy_framebuffer(target, source)
    texture = ctx.texture(SIZE, 4)
    ctx.copy_framebuffer(texture, source)
    return [target.read(components=c, attachment=i, dtype=d) for i, (_, (c, d)) in enumerate(COPIES)] + [
        target.read(attachment=-1, components=1, dtype="f4"), texture.read()]


@pytest.mark.gl
@pytest.mark.changes_llvmpipe_history
def test_copy_framebuffer_converts_as_glblitframebuffer():
    emulated, expected = on_both(_copies)
    for case, ours, theirs in zip(COPIES + ["depth", "texture"], emulated, expected):
        assert ours == theirs, case


def _scissored_depth_clears(ctx):
    """Depth clears through a scissor box: Mesa draws them as a quad, whose depth goes through the viewport
    transform and the fragment's Z24 conversion (a full clear packs the depth otherwise)."""
    fbo = ctx.framebuffer([ctx.renderbuffer((8, 8))], ctx.depth_renderbuffer((8, 8)))
    fbo.use()
    out = []
    for depth in np.linspace(0.0, 1.0, 97):
        fbo.clear(depth=depth)
        fbo.scissor = (1, 2, 5, 3)
        fbo.clear(depth=float(depth) * 0.7 + 0.01)
        fbo.scissor = None
        fbo.clear(depth=float(depth) * 0.3, viewport=(4, 4, 4, 4))
        out.append(fbo.read(attachment=-1, components=1, dtype="f4"))
    return out


@pytest.mark.gl
def test_scissored_depth_clears_as_mesas_quad():
    emulated, expected = on_both(_scissored_depth_clears)
    assert emulated == expected
