"""The 32 bits of texture(), textureLod() and texelFetch() results on sampler2D, one channel per pixel
(floatBitsToUint into the four bytes), for both of llvmpipe's sampling paths: 'f1' textures with REPEAT or
CLAMP_TO_EDGE go through its 8-bit path (weights out of 256, rounding at each lerp), 'f2', 'f4' and 'f1' with
a border colour through its float path (fused lerps). Each band of rows is one texture and sampler state:
NEAREST and LINEAR, REPEAT (power-of-two and other sizes, which llvmpipe wraps differently), CLAMP_TO_EDGE,
CLAMP_TO_BORDER, 1 to 4 components, swizzles, sizes from 1x1, a unit with no texture (Mesa's fallback
texture), textureLod on one level. Coordinates come from an 'f4'
texture read with texelFetch: uniform in [-3, 3], texel centres and edges, the rounding ties of the 8-bit
path, and NaN, infinities, huge values and denormals. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 6                 # lookups per row, rows per configuration
NEAREST, LINEAR = 0x2600, 0x2601


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, tex: sampler2D, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)
    if lookup == 0:
        c = texture(tex, where.xy)
    elif lookup == 1:
        c = textureLod(tex, where.xy, where.z)
    else:
        size = textureSize(tex, 0)
        c = texelFetch(tex, ivec2(where.xy * vec2(size) * 1.5 - 1.0), 0) + vec4(size.xyxy) * 0.0
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (size, components, dtype, filter, repeat, swizzle, border colour or None, lookup: 0 texture, 1 textureLod,
#  2 texelFetch and textureSize)
CONFIGURATIONS = [
    ((3, 5), 4, "f1", LINEAR, True, "RGBA", None, 0),
    ((16, 16), 4, "f1", LINEAR, False, "RGBA", None, 0),
    ((7, 2), 4, "f1", NEAREST, True, "RGBA", None, 0),
    ((4, 8), 4, "f1", NEAREST, False, "RGBA", None, 0),
    ((5, 3), 1, "f1", LINEAR, True, "RRR1", None, 0),
    ((2, 2), 2, "f1", LINEAR, False, "RGBA", None, 1),
    ((1, 1), 3, "f1", LINEAR, True, "BGRA", None, 0),
    ((6, 4), 4, "f1", LINEAR, False, "RGBA", (0.25, 1.5, -1.0, 0.3333), 0),
    ((3, 5), 4, "f1", NEAREST, True, "RGBA", (0.0, 0.0, 0.0, 0.0), 0),
    ((3, 5), 4, "f4", LINEAR, True, "RGBA", None, 0),
    ((16, 16), 4, "f4", LINEAR, False, "RGBA", None, 1),
    ((7, 2), 3, "f4", NEAREST, False, "RGBA", None, 0),
    ((4, 4), 4, "f4", NEAREST, True, "ABGR", None, 0),
    ((5, 3), 2, "f2", LINEAR, True, "RGBA", None, 0),
    ((8, 2), 4, "f2", LINEAR, False, "RGBA", (9.0, -2.5, 1e30, 0.125), 0),
    ((3, 3), 4, "f4", NEAREST, False, "RGBA", (0.5, 0.25, 2.0, -1.0), 0),
    ((5, 3), 4, "f1", LINEAR, True, "RGBA", None, 2),
    ((4, 2), 2, "f4", NEAREST, True, "RGBA", None, 2),
    (None, 0, "", LINEAR, True, "RGBA", None, 0),         # no texture on the unit
    (None, 0, "", LINEAR, True, "RGBA", None, 2),
]
SIZE = (SAMPLES * 4, BAND * len(CONFIGURATIONS))


def coordinates(rng, count):
    """s, t and a level of detail per lookup: uniform, texel centres and edges, ties, specials."""
    values = np.concatenate([rng.uniform(-3, 3, count), rng.integers(-20, 40, count) / 16.0,
                             (rng.integers(-600, 600, count) + 0.5) / (256.0 * rng.choice([3, 5, 7, 16], count)),
                             rng.choice(np.array([np.nan, np.inf, -np.inf, 1e30, -1e30, 3e9, -1e-40, 1e-40, -1e-9,
                                                  0.0, -0.0, 1.0, 0.5, 2.0 ** 24], np.float32), count)])
    return rng.permutation(values.astype(np.float32))[:count]


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(7)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    count = SAMPLES * SIZE[1]
    where = np.stack([coordinates(rng, count), coordinates(rng, count), coordinates(rng, count),
                      np.zeros(count, np.float32)], axis=1)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.astype("f4").tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["tex"].value = 1
    for band, (size, components, dtype, filter_, repeat, swizzle, border, lookup) in enumerate(CONFIGURATIONS):
        sampler = None
        if size is not None:
            itemsize = {"f1": 1, "f2": 2, "f4": 4}[dtype]
            data = rng.integers(0, 256, size[0] * size[1] * components * itemsize, dtype=np.uint8)
            if dtype == "f4":
                data = rng.uniform(-4, 4, size[0] * size[1] * components).astype("f4").view(np.uint8)
            if dtype == "f2":
                data = rng.uniform(-4, 4, size[0] * size[1] * components).astype("f2").view(np.uint8)
            texture = ctx.texture(size, components, data.tobytes(), dtype=dtype)
            texture.filter = (filter_, filter_)
            texture.repeat_x = texture.repeat_y = repeat
            texture.swizzle = swizzle
            texture.use(1)
            if border is not None:
                sampler = ctx.sampler(filter=(filter_, filter_), border_color=border)
                sampler.use(1)
        else:
            ctx.sampler(filter=(filter_, filter_)).clear(1)
            ctx.texture((1, 1), 4).use(2)             # a texture elsewhere; unit 1 holds none
            unbound = ctx.texture((1, 1), 4)
            unbound.use(1)
            unbound.release()
        prog["lookup"].value = lookup
        ctx.viewport = (0, band * BAND, SIZE[0], BAND)
        quad.render()
        if sampler is not None:
            sampler.clear(1)
    return fbo
