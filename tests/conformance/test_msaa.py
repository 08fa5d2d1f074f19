"""4x multisampling against llvmpipe, every sample (notes/llvmpipe-msaa.md): triangles of every kind drawn into
a 4x RGBA8 texture, a 4x RGBA32F texture (gl_FragCoord and a flat id: where each sample was shaded, by which
triangle) and a 4x Z24 depth texture; llvmpipe's samples read back with texelFetch of a sampler2DMS, the
emulator's from its storage, then both resolved by ctx.copy_framebuffer into 1x and read."""
import moderngl
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools import reference
from pipeline.tools.scene import is_emulator, program_pair
from tests.helpers import on_both

SIZE = (100, 76)          # two of llvmpipe's 64x64 tiles each way
W, H = SIZE


def vertex(in_pos: vec4, in_color: vec4, in_id: float) -> {"v_color": vec4, "v_id": flat(float)}:
    return in_pos, in_color, in_id


def fragment(v_color: vec4, v_id: float, gl_FragCoord: vec4) -> {"f_color": vec4, "f_where": vec4}:
    return v_color, vec4(gl_FragCoord.x + 1024.0 * gl_FragCoord.y, gl_FragCoord.z, gl_FragCoord.w, v_id)


def discarding(v_color: vec4, v_id: float, gl_FragCoord: vec4) -> {"f_color": vec4, "f_where": vec4}:
    if v_color.x > 0.6:
        discard()
    return v_color, vec4(gl_FragCoord.x + 1024.0 * gl_FragCoord.y, gl_FragCoord.z, gl_FragCoord.w, v_id)


def derivative(v_color: vec4, v_id: float, gl_FragCoord: vec4) -> {"f_color": vec4, "f_where": vec4}:
    """Shaded in 2x2 quads: helpers at pixels without a covered sample, and centres outside the triangle."""
    return (vec4(dFdx(v_color.x) * 20.0 + 0.5, dFdy(v_color.y) * 20.0 + 0.5, v_color.z, 1.0),
            vec4(dFdx(v_color.w * v_color.w), dFdy(v_color.x), gl_FragCoord.z, v_id))


def _triangles(kind, rng, count):
    """(positions (n, 4), colours (n, 4)) of `count` triangles of a kind."""
    n = 3 * count
    if kind == "random":
        xy = rng.uniform(-1.2, 1.2, (n, 2))
    elif kind == "small":
        xy = np.repeat(rng.uniform(-1, 1, (count, 2)), 3, axis=0) + rng.uniform(-0.06, 0.06, (n, 2))
    elif kind == "thin":
        a, b = rng.uniform(-1.1, 1.1, (count, 2)), rng.uniform(-1.1, 1.1, (count, 2))
        xy = np.stack([a, b, b + rng.uniform(-0.02, 0.02, (count, 2))], axis=1).reshape(n, 2)
    elif kind == "lattice":  # vertices on the 1/8-pixel grid: edges through sample points
        xy = (np.rint(rng.uniform(0, 8 * W, (n, 2))) / 8) / np.array([W, H]) * 2 - 1
    else:
        raise ValueError(kind)
    z = rng.uniform(-0.9, 0.9, (n, 1))
    w = rng.uniform(0.3, 4.0, (n, 1)) if kind == "random" else np.ones((n, 1))
    positions = np.concatenate([xy * w, z * w, w], axis=1)
    return positions, rng.uniform(0, 1, (n, 4))


def _mesh(rng, columns, rows):
    """A grid of shared-edge triangles with jittered inner vertices."""
    xs, ys = np.meshgrid(np.linspace(-1.05, 1.05, columns + 1), np.linspace(-1.05, 1.05, rows + 1))
    points = np.stack([xs, ys], axis=-1)
    points[1:-1, 1:-1] += rng.uniform(-0.3, 0.3, (rows - 1, columns - 1, 2)) / np.array([columns, rows])
    corners = []
    for j in range(rows):
        for i in range(columns):
            a, b, c, d = points[j, i], points[j, i + 1], points[j + 1, i], points[j + 1, i + 1]
            corners += [a, b, d, a, d, c]
    xy = np.array(corners)
    n = len(xy)
    return np.concatenate([xy, rng.uniform(-0.5, 0.5, (n, 1)), np.ones((n, 1))], axis=1), rng.uniform(0, 0.4, (n, 4))


CASES = {
    "random, depth <": dict(kind="random"),
    "random, depth >": dict(kind="random", depth_func=">"),
    "small, depth <=": dict(kind="small", depth_func="<="),
    "thin": dict(kind="thin"),
    "on the sample lattice": dict(kind="lattice"),
    "shared-edge mesh, additive blending": dict(kind="mesh", blend=moderngl.ADDITIVE_BLENDING, depth=False),
    "default blending": dict(kind="random", blend=moderngl.DEFAULT_BLENDING),
    "discard": dict(kind="random", shader=discarding),
    "derivatives (quads)": dict(kind="small", shader=derivative),
    "polygon offset": dict(kind="random", polygon_offset=(1.5, 2.0), twice=True),
    "scissor (13, 9, 30, 22)": dict(kind="random", scissor=(13, 9, 30, 22)),
    "scissor at a tile edge (64, 7, 30, 60)": dict(kind="random", scissor=(64, 7, 30, 60)),
    "scissor (63, 65, 30, 9)": dict(kind="random", scissor=(63, 65, 30, 9)),
    # a triangle whose box misses the scissor's is dropped, even where it would leak (fuzz-states seed 31 case 1263)
    "scissor (37, 5, 60, 70), small triangles": dict(kind="small", scissor=(37, 5, 60, 70)),
    "GL_MULTISAMPLE off": dict(kind="random", multisample=False),
    "GL_MULTISAMPLE off, scissor": dict(kind="random", multisample=False, scissor=(13, 9, 30, 22)),
    "GL_MULTISAMPLE off, derivatives": dict(kind="small", multisample=False, shader=derivative),
    # drawn as into 1x (llvmpipe's MSAA lines and points have rules of their own, refused)
    "GL_MULTISAMPLE off, points": dict(kind="random", multisample=False, mode=moderngl.POINTS),
    "GL_MULTISAMPLE off, lines": dict(kind="random", multisample=False, mode=moderngl.LINES),
}


def _draw(ctx, kind="random", depth_func="<", blend=None, depth=True, shader=fragment, polygon_offset=None,
          twice=False, scissor=None, multisample=True, mode=moderngl.TRIANGLES, seed=2027):
    rng = np.random.default_rng(seed)
    colour, where = ctx.texture(SIZE, 4, samples=4), ctx.texture(SIZE, 4, samples=4, dtype="f4")
    depth_texture = ctx.depth_texture(SIZE, samples=4)
    fbo = ctx.framebuffer([colour, where], depth_texture)
    fbo.use()
    fbo.clear(*rng.uniform(0, 1, 3), -3.0, depth=float(rng.uniform(0.3, 1.0)))
    positions, colours = _mesh(rng, 13, 9) if kind == "mesh" else _triangles(kind, rng, 150 if kind == "small" else 40)
    ids = np.repeat(np.arange(len(positions) // 3), 3)[:, None]
    rows = np.concatenate([positions, colours, ids], axis=1).astype("f4")
    prog = program_pair(ctx, python=(vertex, shader))
    vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f 4f 1f", "in_pos", "in_color", "in_id")])
    if depth:
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = depth_func
    if blend:
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = blend
    if polygon_offset:
        ctx.polygon_offset = polygon_offset
    if scissor:
        fbo.scissor = scissor
    ctx.multisample = multisample
    ctx.point_size, ctx.line_width = 5.0, 3.0
    vao.render(mode)
    if twice:
        ctx.polygon_offset = (0.0, 0.0)
        ctx.depth_func = "<="
        vao.render()
    ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
    ctx.blend_func, ctx.depth_func, ctx.polygon_offset, ctx.multisample = moderngl.DEFAULT_BLENDING, "<", (0, 0), True
    ctx.point_size, ctx.line_width = 1.0, 1.0
    fbo.scissor = None
    fbo.use()
    samples = _samples(ctx, colour, where, depth_texture)
    resolved = ctx.framebuffer([ctx.renderbuffer(SIZE, 4), ctx.renderbuffer(SIZE, 4, dtype="f4")],
                               ctx.depth_renderbuffer(SIZE))
    ctx.copy_framebuffer(resolved, fbo)
    return samples + [np.frombuffer(resolved.read(components=4), np.uint8).reshape(H, W, 4),
                      np.frombuffer(resolved.read(components=4, attachment=1, dtype="f4"), np.float32).reshape(H, W, 4),
                      np.frombuffer(resolved.read(components=1, attachment=-1, dtype="f4"), np.float32).reshape(H, W)]


FETCH_VERTEX = """#version 330
in vec2 in_pos;
void main() { gl_Position = vec4(in_pos, 0.0, 1.0); }
"""
FETCH_FRAGMENT = """#version 330
uniform sampler2DMS colour, where, depth;
uniform int sample_index;
layout(location = 0) out vec4 f_colour;
layout(location = 1) out vec4 f_where;
layout(location = 2) out vec4 f_depth;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    f_colour = texelFetch(colour, p, sample_index);
    f_where = texelFetch(where, p, sample_index);
    f_depth = texelFetch(depth, p, sample_index);
}
"""


def _samples(ctx, colour, where, depth):
    """[RGBA8 (H, W, 4 samples, 4), RGBA32F (H, W, 4, 4), Z24 (H, W, 4)]: the emulator's as stored, llvmpipe's
    read with texelFetch (an 8-bit value as k * float32(1/255), a Z24 one as z * float32(1/0xffffff)), one
    sample per pass, into 1x float targets."""
    if is_emulator(ctx):
        return [colour.array.copy(), where.array.copy(), depth.array.copy()]
    prog = ctx.program(vertex_shader=FETCH_VERTEX, fragment_shader=FETCH_FRAGMENT)
    for unit, (name, texture) in enumerate((("colour", colour), ("where", where), ("depth", depth))):
        texture.use(unit)
        prog[name] = unit
    targets = [ctx.texture(SIZE, 4, dtype="f4") for _ in range(3)]
    fbo = ctx.framebuffer(targets)
    fbo.use()
    quad = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    vao = ctx.vertex_array(prog, [(quad, "2f", "in_pos")])
    per_sample = []
    for s in range(4):
        prog["sample_index"] = s
        vao.render()
        per_sample.append([np.frombuffer(t.read(), np.float32).reshape(H, W, 4) for t in targets])
    colours, wheres, depths = (np.stack([p[i] for p in per_sample], axis=2) for i in range(3))
    bytes_ = np.rint(colours * 255).astype(np.uint8)
    assert (bytes_.astype(np.float32) * np.float32(1 / 255) == colours).all()
    return [bytes_, wheres, _z24_of(depths[..., 0])]


def _z24_of(fetched):
    """The Z24 values whose texelFetch is `fetched`: z * float32(1/0xffffff) inverted exactly."""
    guess = np.rint(fetched.astype(np.float64) * 0xFFFFFF).astype(np.int64)
    found = np.full(fetched.shape, -1)
    for step in (0, -1, 1, -2, 2):
        candidate = guess + step
        exact = (candidate.astype(np.float32) * np.float32(1 / 0xFFFFFF) == fetched) & (found < 0)
        found = np.where(exact, candidate, found)
    assert (found >= 0).all()
    return found.astype(np.uint32)


NAMES = ("RGBA8 samples", "RGBA32F samples", "Z24 samples", "resolved RGBA8", "resolved RGBA32F", "resolved depth")


@pytest.mark.gl
@pytest.mark.parametrize("case", CASES)
def test_every_sample_and_the_resolve_as_llvmpipe(case):
    emulated, expected = on_both(lambda ctx: _draw(ctx, **CASES[case]))
    mismatches = {name: int((ours.view(np.uint8) != theirs.view(np.uint8)).sum())
                  for name, ours, theirs in zip(NAMES, emulated, expected)}
    assert not any(mismatches.values()), mismatches
    drawn = (emulated[1][..., 3] != -3.0).sum()
    assert drawn > 500, f"only {drawn} samples drawn: the case tests little"


@pytest.mark.gl
def test_the_debug_loop_draws_every_sample_as_llvmpipe():
    case = CASES["derivatives (quads)"] | {"kind": "thin"}
    emulated = _draw(pipeline.create_context(debug=True), **case)
    ctx = reference.create_context()
    reference.reset_state(ctx)
    with ctx:
        expected = _draw(ctx, **case)
    for name, ours, theirs in zip(NAMES, emulated, expected):
        assert (ours.view(np.uint8) == theirs.view(np.uint8)).all(), name


def quad_vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def fetch_samples(gl_FragCoord: vec4, *, colour: sampler2DMS, signed: isampler2DMS, depth: sampler2DMS,
                  sample_index: int) -> {"f_colour": vec4, "f_signed": ivec4, "f_depth": vec4}:
    """One sample of every pixel (and of some outside the texture: the target is larger) and textureSize."""
    p = ivec2(gl_FragCoord.xy) - ivec2(1, 2)
    size = textureSize(colour) + textureSize(signed) * 10 + textureSize(depth) * 100
    return (texelFetch(colour, p, sample_index), texelFetch(signed, p, sample_index),
            vec4(texelFetch(depth, p, sample_index).x, float(size.x), float(size.y), 0.0))


def _fetched(ctx):
    """4x textures drawn into, then every sample read by texelFetch of a (i)sampler2DMS, indices 0 to 3 and
    beyond (zeros, as outside the texture)."""
    rng = np.random.default_rng(11)
    colour, signed = ctx.texture(SIZE, 4, samples=4), ctx.texture(SIZE, 4, samples=4, dtype="i4")
    depth = ctx.depth_texture(SIZE, samples=4)
    fbo = ctx.framebuffer([colour, signed], depth)
    fbo.use()
    fbo.clear(0.25, 0.5, 0.75, 1.0, depth=0.75)
    ctx.enable(moderngl.DEPTH_TEST)
    positions, colours = _triangles("random", rng, 30)
    rows = np.concatenate([positions, colours, np.zeros((len(positions), 1))], axis=1).astype("f4")
    prog = program_pair(ctx, python=(vertex, integer_output))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f 4f 1f", "in_pos", "in_color", "in_id")]).render()
    ctx.disable(moderngl.DEPTH_TEST)
    targets = [ctx.texture((W + 3, H + 4), 4, dtype=d) for d in ("f4", "i4", "f4")]
    out = ctx.framebuffer(targets)
    out.use()
    reader = program_pair(ctx, python=(quad_vertex, fetch_samples))
    for unit, (name, texture) in enumerate((("colour", colour), ("signed", signed), ("depth", depth))):
        texture.use(unit)
        reader[name] = unit
    quad = ctx.vertex_array(reader, [(ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes()), "2f", "in_pos")])
    found = []
    for s in (0, 1, 2, 3, 4, -1):
        reader["sample_index"] = s
        quad.render()
        found += [t.read() for t in targets]
    return found


def integer_output(v_color: vec4, v_id: float) -> {"f_color": vec4, "f_signed": ivec4}:
    return v_color, ivec4(int(v_color.x * 3e5) - 100000, int(v_color.y * 200.0), -7, int(v_id))


@pytest.mark.gl
def test_texel_fetch_of_a_sampler2DMS_reads_every_sample_as_llvmpipe():
    emulated, expected = on_both(_fetched)
    assert len(emulated) == len(expected) == 18
    for k, (ours, theirs) in enumerate(zip(emulated, expected)):
        assert ours == theirs, f"sample index {(0, 1, 2, 3, 4, -1)[k // 3]}, output {k % 3}"


def uniform_colour(*, value: vec4) -> {"f_float": vec4, "f_half": vec2}:
    return value, value.xy          # as given: arithmetic here would flush a denormal


def _resolved_signs_and_denormals(ctx):
    """Samples of -0.0 and of float32 denormals resolved: the resolve shader sums from +0.0 under DAZ/FTZ."""
    multisampled = ctx.framebuffer([ctx.renderbuffer((6, 4), 4, samples=4, dtype="f4"),
                                    ctx.renderbuffer((6, 4), 2, samples=4, dtype="f2")])
    multisampled.use()
    multisampled.clear(-0.0, -1e-8, 0.0, -0.0)                    # the half of -1e-8 toward zero: -0.0
    prog = program_pair(ctx, python=(quad_vertex, uniform_colour))
    prog["value"].value = (3e-39, -2e-39, 1e-38, -2e-38)
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1], "f4").tobytes())   # half of the pixels, some samples
    ctx.vertex_array(prog, [(quad, "2f", "in_pos")]).render()
    resolved = ctx.framebuffer([ctx.renderbuffer((6, 4), 4, dtype="f4"), ctx.renderbuffer((6, 4), 2, dtype="f2")])
    ctx.copy_framebuffer(resolved, multisampled)
    return [resolved.read(components=4, dtype="f4"), resolved.read(components=2, attachment=1, dtype="f2")]


@pytest.mark.gl
def test_the_resolve_sums_from_zero_with_denormals_flushed():
    """Found by fuzz-states (seed 31, case 29): four -0.0 samples resolve to +0.0."""
    emulated, expected = on_both(_resolved_signs_and_denormals)
    assert emulated == expected


def _scissored_clears(ctx):
    """fbo.clear under scissors (one leaking for draws, one at a tile edge) writes every sample of the box only."""
    colour, where = ctx.texture(SIZE, 4, samples=4), ctx.texture(SIZE, 4, samples=4, dtype="f4")
    depth = ctx.depth_texture(SIZE, samples=4)
    fbo = ctx.framebuffer([colour, where], depth)
    fbo.use()
    fbo.clear(0.2, 0.3, 0.4, 0.5, depth=0.25)
    for box, value in (((13, 9, 30, 22), 0.75), ((64, 7, 30, 22), 0.5)):
        fbo.scissor = box
        fbo.clear(0.9, 0.8, value, 0.6, depth=value)
    fbo.scissor = None
    fbo.use()
    return _samples(ctx, colour, where, depth)


@pytest.mark.gl
def test_scissored_clears_write_every_sample_of_the_box():
    emulated, expected = on_both(_scissored_clears)
    for name, ours, theirs in zip(NAMES, emulated, expected):
        assert (ours.view(np.uint8) == theirs.view(np.uint8)).all(), name
