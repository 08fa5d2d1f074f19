"""The mipmapped lookups of sampling.filtering against llvmpipe itself, bit for bit: textureLod, texture()
in a fragment shader (its quad's rho^2 from lod.quad_rho2), texture(, bias) and textureGrad, on RGBA8 and
RGBA32F textures whose levels hold random texels, with every mipmap min filter, mag NEAREST and LINEAR,
sampler min/max lods, base and max levels and a texture lod bias. Per quad, the coordinates are designed as
in notes/checks/derivatives_lod.py: rho from 2^-3 to beyond the last level, anisotropic and rotated, exact
powers of two (the rounding ties), some NaN and infinite; per pixel, lods and biases on ties and specials.

Left out: a per-pixel lod with different min and mag image filters, and texture() with them on the float
path, where llvmpipe chooses the filter for 8 pixels at once (api/program.py refuses those draws)."""
import ctypes

import moderngl
import numba
import numpy as np
import pytest

from pipeline.kernels.denormals import flushed_denormals
from pipeline.sampling.filtering import IMAGES
from pipeline.sampling.lod import gradient_rho2, quad_rho2

lookup, lookup_implicit, lookup_biased, lookup_gradient = IMAGES
from pipeline.tools import reference

from .views import level_count, mipmapped_view, random_levels

W, H = 64, 32
FRAGMENT = """#version 330
uniform sampler2D data; uniform sampler2D grads; uniform sampler2D tex; out vec4 f;
void main() { ivec2 p = ivec2(gl_FragCoord.xy); vec4 d = texelFetch(data, p, 0); vec4 g = texelFetch(grads, p, 0);
    f = %s; }"""
LOOKUPS = {"lod": "textureLod(tex, d.xy, d.z)", "implicit": "texture(tex, d.xy)",
           "bias": "texture(tex, d.xy, d.z)", "gradient": "textureGrad(tex, d.xy, g.xy, g.zw)"}
KINDS = list(LOOKUPS)
MIPMAP_FILTERS = (moderngl.NEAREST_MIPMAP_NEAREST, moderngl.LINEAR_MIPMAP_NEAREST, moderngl.NEAREST_MIPMAP_LINEAR,
                  moderngl.LINEAR_MIPMAP_LINEAR)
LINEAR_IMAGE = {moderngl.NEAREST: False, moderngl.LINEAR: True, moderngl.NEAREST_MIPMAP_NEAREST: False,
                moderngl.LINEAR_MIPMAP_NEAREST: True, moderngl.NEAREST_MIPMAP_LINEAR: False,
                moderngl.LINEAR_MIPMAP_LINEAR: True}
GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, GL_TEXTURE_MAX_LEVEL, GL_TEXTURE_LOD_BIAS = 0x0DE1, 0x813C, 0x813D, 0x8501
SPECIAL_LODS = np.array([np.nan, np.inf, -np.inf, 1e10, -1e10, -0.0, 1e-40, 2147483520.0, 0.0, 1.0], np.float32)


def _cases():
    """(size, dtype, (min, mag) filter, kind, state) of each comparison."""
    cases = []
    for size in ((37, 23), (64, 64), (5, 100)):
        for dtype in ("f1", "f4"):
            for min_filter in MIPMAP_FILTERS:
                for mag_filter in (moderngl.LINEAR, moderngl.NEAREST):
                    for kind in KINDS:
                        if LINEAR_IMAGE[min_filter] == LINEAR_IMAGE[mag_filter] or (kind, dtype) == ("implicit", "f1"):
                            cases.append((size, dtype, (min_filter, mag_filter), kind, {}))
        for filter_ in ((moderngl.LINEAR, moderngl.NEAREST), (moderngl.NEAREST, moderngl.LINEAR)):
            cases.append((size, "f1", filter_, "implicit", {}))
    states = [dict(lods=(0.0, 3.25)), dict(lods=(1.5, 1000.0)), dict(lods=(-2.0, 4.0)), dict(lods=(2.0, 2.0)),
              dict(base=1), dict(base=2, max_level=4), dict(lod_bias=1.5), dict(lod_bias=-0.75), dict(lod_bias=0.3)]
    for state in states:
        for dtype in ("f1", "f4"):
            for filter_ in ((moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST),
                            (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR),
                            (moderngl.NEAREST_MIPMAP_LINEAR, moderngl.NEAREST)):
                for kind in KINDS:
                    cases.append(((48, 80), dtype, filter_, kind, state))
    return cases


def _pixels(quads):
    """[H/2, W/2, 4] quad lanes (top-left, top-right, bottom-left, bottom-right) -> [H, W] pixels."""
    return quads.reshape(H // 2, W // 2, 2, 2).transpose(0, 2, 1, 3).reshape(H, W)


def _inputs(rng, width, height, levels):
    """(data, grads): per pixel s, t, lod or bias, 0; and textureGrad's dPdx, dPdy."""
    count = (H // 2) * (W // 2)
    magnitude = np.exp2(rng.uniform(-3, levels + 1.5, count))
    angle = rng.uniform(0, 2 * np.pi, count)
    across = angle + np.pi / 2 + rng.normal(0, 0.3, count)
    stretch = np.exp2(rng.uniform(-3, 0, count))
    dsdx, dtdx = magnitude * np.cos(angle) / width, magnitude * np.sin(angle) / height
    dsdy, dtdy = magnitude * stretch * np.cos(across) / width, magnitude * stretch * np.sin(across) / height
    exact = rng.random(count) < 0.35            # rho^2 an exact power of two: the rounding ties
    power = np.exp2(rng.integers(-4, 2 * levels + 3, count) / 2.0)
    dsdx, dtdx = np.where(exact, power / width, dsdx), np.where(exact, 0, dtdx)
    dsdy, dtdy = np.where(exact, 0, dsdy), np.where(exact, power / height * 0.5, dtdy)
    s0, t0 = rng.uniform(-0.5, 1.5, count), rng.uniform(-0.5, 1.5, count)
    s0, t0 = np.where(exact, np.round(s0 * 64) / 64, s0), np.where(exact, np.round(t0 * 64) / 64, t0)
    s = np.stack([s0, s0 + dsdx, s0 + dsdy, rng.uniform(0, 1, count)], -1).astype(np.float32)
    t = np.stack([t0, t0 + dtdx, t0 + dtdy, rng.uniform(0, 1, count)], -1).astype(np.float32)
    special = rng.random(s.shape) < 0.01
    s[special] = rng.choice(np.array([np.nan, np.inf, -np.inf, 1e30], np.float32), int(special.sum()))
    z = rng.uniform(-2, levels + 1, (H, W))
    z = np.where(rng.random((H, W)) < 0.3, np.round(z * 2) / 2, z).astype(np.float32)
    chosen = rng.random((H, W)) < 0.08
    z[chosen] = rng.choice(SPECIAL_LODS, int(chosen.sum()))
    grads = np.exp2(rng.uniform(-3, levels + 1.5, (H, W, 4))) * rng.choice([-1, 1], (H, W, 4))
    grads[..., 0::2] /= width
    grads[..., 1::2] /= height
    grads *= rng.random((H, W, 4)) < 0.9
    tie = rng.random((H, W)) < 0.3
    grads[tie] = 0
    grads[tie, 0] = np.exp2(rng.integers(-4, 2 * levels + 3, int(tie.sum())) / 2.0) / width
    odd = rng.random((H, W, 4)) < 0.02
    grads[odd] = rng.choice(np.array([np.nan, np.inf, -np.inf]), int(odd.sum()))
    data = np.stack([_pixels(s.reshape(H // 2, W // 2, 4)), _pixels(t.reshape(H // 2, W // 2, 4)), z,
                     np.zeros((H, W), np.float32)], -1)
    return data.astype(np.float32), grads.astype(np.float32)


def _gl():
    """libOpenGL through GLVND, for the texture parameters moderngl does not set (base and max level, lod bias)."""
    for name in ("libOpenGL.so.0", "libGL.so.1"):
        try:
            library = ctypes.CDLL(name)
            break
        except OSError:
            pass
    library.glTexParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
    library.glTexParameterf.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_float]
    return library


def _llvmpipe(levels, dtype, filter_, kind, data, grads, lods=None, base=0, max_level=1000, lod_bias=0.0):
    ctx = reference.create_context()
    height, width = levels[0].shape[:2]
    texture = ctx.texture((width, height), 4, dtype=dtype)
    texture.build_mipmaps()
    for k, level in enumerate(levels):
        texture.write(level.tobytes(), level=k)
    texture.filter = filter_
    texture.use(2)
    gl = _gl()
    if base:
        gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, base)
    if max_level != 1000:
        gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, max_level)
    if lod_bias:
        gl.glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS, lod_bias)
    sampler = None
    if lods is not None:
        sampler = ctx.sampler(filter=filter_, min_lod=lods[0], max_lod=lods[1])
        sampler.use(2)
    inputs = []
    for unit, array in enumerate((data, grads)):
        inputs.append(ctx.texture((W, H), 4, array.tobytes(), dtype="f4"))
        inputs[-1].filter = (moderngl.NEAREST, moderngl.NEAREST)
        inputs[-1].use(unit)
    program = ctx.program(vertex_shader="#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }",
                          fragment_shader=FRAGMENT % LOOKUPS[kind])
    for unit, name in enumerate(("data", "grads", "tex")):
        if name in program:
            program[name].value = unit
    vertices = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    quad = ctx.vertex_array(program, [(vertices, "2f", "p")])
    target = ctx.texture((W, H), 4, dtype="f4")
    framebuffer = ctx.framebuffer([target])
    framebuffer.use()
    ctx.viewport = (0, 0, W, H)
    framebuffer.clear()
    quad.render()
    result = np.frombuffer(framebuffer.read(components=4, dtype="f4"), np.float32).reshape(H, W, 4).copy()
    if sampler is not None:
        sampler.clear(2)
        sampler.release()
    for thing in [quad, vertices, program, framebuffer, target, texture] + inputs:
        thing.release()
    return result


@numba.njit
def _emulated(view, data, grads, kind, out):
    for y in range(data.shape[0]):
        for x in range(data.shape[1]):
            s, t, z = data[y, x, 0], data[y, x, 1], data[y, x, 2]
            if kind == 0:
                channels = lookup(view, (s, t, 0, 0, 0), z, True)
            elif kind == 3:
                channels = lookup_gradient(view, (s, t, 0, 0, 0), gradient_rho2(view.ints, grads[y, x, 0], grads[y, x, 1],
                                                                         grads[y, x, 2], grads[y, x, 3]))
            else:
                left, bottom = x - x % 2, y - y % 2
                rho2 = quad_rho2(view.ints, data[bottom, left, 0], data[bottom, left, 1], data[bottom, left + 1, 0],
                                 data[bottom, left + 1, 1], data[bottom + 1, left, 0], data[bottom + 1, left, 1])
                channels = lookup_implicit(view, (s, t, 0, 0, 0), rho2) if kind == 1 else lookup_biased(view, (s, t, 0, 0, 0), rho2, z)
            for channel in range(4):
                out[y, x, channel] = channels[channel]


@pytest.mark.gl
@pytest.mark.parametrize("kind", KINDS)
def test_mipmapped_lookups_are_llvmpipes(kind):
    rng = np.random.default_rng(KINDS.index(kind) + 101)
    mismatches, compared = [], 0
    cases = [case for case in _cases() if case[3] == kind]
    for case, (size, dtype, filter_, _, state) in enumerate(cases):
        levels = random_levels(rng, size[0], size[1], dtype)
        base = state.get("base", 0)
        data, grads = _inputs(rng, max(1, size[0] >> base), max(1, size[1] >> base), level_count(*size) - base)
        wanted = _llvmpipe(levels, dtype, filter_, kind, data, grads, **state)
        view = mipmapped_view(levels, filter_, dtype, **state)
        got = np.zeros((H, W, 4), np.float32)
        with flushed_denormals():
            _emulated(view, data, grads, KINDS.index(kind), got)
            if case % 8 == 0:                  # and as plain Python (debug mode), on some cases
                debugged = np.zeros((H, W, 4), np.float32)
                with np.errstate(all="ignore"):
                    _emulated.py_func(view, data, grads, KINDS.index(kind), debugged)
                assert (debugged.view(np.int32) == got.view(np.int32)).all(), (size, dtype, filter_, state)
        wrong = (got.view(np.int32) != wanted.view(np.int32)).any(-1)
        compared += wrong.size
        if wrong.any():
            y, x = np.argwhere(wrong)[0]
            mismatches.append(f"{size} {dtype} {filter_} {state}: {int(wrong.sum())} pixels, first at ({x}, {y}) "
                              f"data {data[y, x]} grads {grads[y, x]}: {got[y, x]} != {wanted[y, x]}")
    assert not mismatches, f"{len(mismatches)} cases of {compared // (W * H)} differ:\n" + "\n".join(mismatches[:10])
