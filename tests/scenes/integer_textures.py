"""isampler2D and usampler2D: texture(), textureLod() and texelFetch() of every integer dtype ('u1', 'u2',
'u4', 'i1', 'i2', 'i4'), one 32-bit channel per pixel, with REPEAT, CLAMP_TO_EDGE and border colours (an
integer texture's border is the colour's float bits, clamped to the channel's range), 1 to 4 components,
and the textures GL calls incomplete: an integer texture with a LINEAR filter and a unit with no texture,
which Mesa reads through its fallback texture, giving the float bits (0, 0, 0, 0x3F800000). Coordinates come
from an 'f4' texture: uniform in [-3, 3], texel edges, NaN, infinities, huge values. One Python source:
OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 4
NEAREST, LINEAR = 0x2600, 0x2601


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, signed_tex: isampler2D, unsigned_tex: usampler2D, coords: sampler2D,
             lookup: int, signed: bool) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)
    cell = ivec2(where.xy * 6.0) - 2
    if signed:
        if lookup == 0:
            c = uvec4(texture(signed_tex, where.xy))
        elif lookup == 1:
            c = uvec4(textureLod(signed_tex, where.xy, where.z))
        else:
            c = uvec4(texelFetch(signed_tex, cell, 0) + textureSize(signed_tex, 0).xyxy * 0)
    elif lookup == 0:
        c = texture(unsigned_tex, where.xy)
    elif lookup == 1:
        c = textureLod(unsigned_tex, where.xy, where.z)
    else:
        c = texelFetch(unsigned_tex, cell, 0) + uvec4(textureSize(unsigned_tex, 0).xyxy) * uint(0)
    return pack(c[pixel.x % 4])


# (size, components, dtype, filter, repeat, border colour or None, lookup: 0 texture, 1 textureLod, 2 texelFetch)
CONFIGURATIONS = [
    ((3, 5), 4, "u1", NEAREST, True, None, 0),
    ((4, 4), 4, "i1", NEAREST, False, None, 0),
    ((5, 2), 2, "u2", NEAREST, True, None, 1),
    ((2, 8), 3, "i2", NEAREST, False, None, 0),
    ((7, 3), 4, "u4", NEAREST, True, None, 0),
    ((4, 2), 1, "i4", NEAREST, False, None, 2),
    ((3, 3), 4, "u1", NEAREST, True, (1.0, -1.0, 300.0, 0.5), 0),
    ((3, 3), 4, "i1", NEAREST, True, (1.0, -1.0, -300.0, 0.5), 0),
    ((3, 3), 4, "u2", NEAREST, False, (2.0, 1e-40, -0.0, 1e9), 0),
    ((3, 3), 4, "i4", NEAREST, True, (-2.5, 7.0, 0.0, 1.0), 0),
    ((4, 4), 4, "u1", LINEAR, True, None, 0),             # incomplete: LINEAR on an integer texture
    ((4, 4), 4, "i2", LINEAR, True, None, 2),
    (None, 0, "i4", NEAREST, True, None, 0),              # no texture on the unit
    (None, 0, "u4", NEAREST, True, None, 2),
]
SIZE = (SAMPLES * 4, BAND * len(CONFIGURATIONS))


def coordinates(rng, count):
    values = np.concatenate([rng.uniform(-3, 3, count), rng.integers(-20, 40, count) / 16.0,
                             rng.choice(np.array([np.nan, np.inf, -np.inf, 1e30, -1e30, 3e9, -1e-40, -1e-9, 0.0,
                                                  1.0, 0.5], np.float32), count)])
    return rng.permutation(values.astype(np.float32))[:count]


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(11)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    count = SAMPLES * SIZE[1]
    where = np.stack([coordinates(rng, count), coordinates(rng, count), coordinates(rng, count),
                      np.zeros(count, np.float32)], axis=1)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.astype("f4").tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["signed_tex"].value = 1
    prog["unsigned_tex"].value = 2
    for band, (size, components, dtype, filter_, repeat, border, lookup) in enumerate(CONFIGURATIONS):
        unit = 1 if dtype.startswith("i") else 2
        sampler = None
        if size is not None:
            itemsize = int(dtype[1])
            data = rng.integers(0, 256, size[0] * size[1] * components * itemsize, dtype=np.uint8)
            texture = ctx.texture(size, components, data.tobytes(), dtype=dtype)
            texture.filter = (filter_, filter_)
            texture.repeat_x = texture.repeat_y = repeat
            texture.use(unit)
            if border is not None:
                sampler = ctx.sampler(filter=(filter_, filter_), border_color=border)
                sampler.use(unit)
        else:
            unbound = ctx.texture((1, 1), 4, dtype=dtype)
            unbound.use(unit)
            unbound.release()
        prog["lookup"].value = lookup
        prog["signed"].value = dtype.startswith("i")
        ctx.viewport = (0, band * BAND, SIZE[0], BAND)
        quad.render()
        if sampler is not None:
            sampler.clear(unit)
    return fbo
