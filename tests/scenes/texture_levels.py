"""The 32 bits of textureLod() and textureSize() on mipmapped sampler2D textures, one channel per pixel
(floatBitsToUint into the four bytes): which level(s) a lod selects and how they are weighed, as llvmpipe
does it (notes/llvmpipe-derivatives-lod.md section 2). Each band of rows is one texture and sampler state:
'f1' (llvmpipe's 8-bit path, weights out of 256) and 'f4' (its float path, fused lerps), every mipmap min
filter with the mag filter of the same image filter (api/program.py refuses the others), square,
non-square and non-power-of-two sizes, 1, 3 and 4 components, samplers with min and max lods (equal ones,
and a negative min lod, which Mesa keeps as 0), a base and max level from build_mipmaps, levels written
with random texels or made by build_mipmaps. The lods run from -2 to beyond the last level, on the rounding
ties (.5 and whole numbers) and NaN, infinities, huge and denormal values; textureSize's lod is one per 4x2
pixels (llvmpipe takes the first pixel's for all 8). Coordinates come from an 'f4' texture read with
texelFetch. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 6                 # lookups per row, rows per configuration (even: 4x2 pixel groups)
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 0x2700, 0x2701
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2702, 0x2703


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, tex: sampler2D, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    if lookup == 0:
        where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)
        c = textureLod(tex, where.xy, where.z)
    else:
        where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
        level = int(where.z)
        c = vec4(vec2(textureSize(tex, level)), vec2(textureSize(tex, level + 1)))
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (size, components, dtype, (min, mag) filter, sampler (min_lod, max_lod) or None, build_mipmaps (base,
#  max_level), levels: True written with random texels, False as build_mipmaps made them; lookup:
#  0 textureLod, 1 textureSize)
CONFIGURATIONS = [
    ((37, 23), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), True, 0),
    ((37, 23), 4, "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), None, (0, 1000), True, 0),
    ((37, 23), 4, "f1", (LINEAR_MIPMAP_NEAREST, LINEAR), None, (0, 1000), True, 0),
    ((37, 23), 4, "f1", (NEAREST_MIPMAP_LINEAR, NEAREST), None, (0, 1000), True, 0),
    ((64, 64), 4, "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), True, 0),
    ((64, 64), 4, "f4", (NEAREST_MIPMAP_NEAREST, NEAREST), None, (0, 1000), True, 0),
    ((64, 64), 4, "f4", (LINEAR_MIPMAP_NEAREST, LINEAR), None, (0, 1000), True, 0),
    ((64, 64), 4, "f4", (NEAREST_MIPMAP_LINEAR, NEAREST), None, (0, 1000), True, 0),
    ((5, 100), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), True, 0),
    ((256, 8), 4, "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), True, 0),
    ((16, 16), 3, "f1", (NEAREST_MIPMAP_LINEAR, NEAREST), None, (0, 1000), True, 0),
    ((24, 9), 1, "f4", (LINEAR_MIPMAP_NEAREST, LINEAR), None, (0, 1000), True, 0),
    ((48, 80), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), (0.0, 3.25), (0, 1000), True, 0),
    ((48, 80), 4, "f4", (NEAREST_MIPMAP_LINEAR, NEAREST), (1.5, 1000.0), (0, 1000), True, 0),
    ((48, 80), 4, "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), (2.0, 2.0), (0, 1000), True, 0),
    ((48, 80), 4, "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), (-2.0, 4.0), (0, 1000), True, 0),
    ((48, 80), 4, "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), (-2.0, 0.0), (0, 1000), True, 0),
    ((40, 24), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (1, 4), True, 0),
    ((40, 24), 4, "f4", (NEAREST_MIPMAP_NEAREST, NEAREST), None, (2, 1000), True, 0),
    ((16, 16), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), False, 0),
    ((13, 7), 4, "f4", (LINEAR_MIPMAP_NEAREST, LINEAR), None, (0, 1000), False, 0),
    ((37, 23), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (0, 1000), False, 1),
    ((5, 100), 4, "f4", (NEAREST_MIPMAP_NEAREST, NEAREST), None, (0, 1000), False, 1),
    ((40, 24), 4, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), None, (1, 3), False, 1),
]
SIZE = (SAMPLES * 4, BAND * len(CONFIGURATIONS))
SPECIAL_LODS = np.array([np.nan, np.inf, -np.inf, 1e10, -1e10, 3e9, -0.0, 1e-40, -1e-40, 0.0, 2147483520.0],
                        np.float32)
SPECIAL_COORDINATES = np.array([np.nan, np.inf, -np.inf, 1e30, -1e-40, 0.0, 1.0, 0.5], np.float32)


def level_count(size):
    """1 + floor(log2 of the largest side) (numpy's maximum: the dialect's max shadows Python's here)."""
    return int(np.maximum(size[0], size[1])).bit_length()


def lods(rng, count, levels):
    """Lods from -2 to beyond the last level: uniform, on .5 and whole numbers (the rounding ties), specials."""
    values = rng.uniform(-2, levels + 1.5, count)
    values = np.where(rng.random(count) < 0.3, np.round(values * 2) / 2, values)
    values = np.where(rng.random(count) < 0.1, np.round(values), values).astype(np.float32)
    special = rng.random(count) < 0.12
    values[special] = rng.choice(SPECIAL_LODS, int(special.sum()))
    return values


def coordinates(rng, count):
    values = rng.uniform(-0.5, 1.5, count).astype(np.float32)
    special = rng.random(count) < 0.05
    values[special] = rng.choice(SPECIAL_COORDINATES, int(special.sum()))
    return values


def level_texels(rng, size, components, dtype):
    if dtype == "f1":
        return rng.integers(0, 256, size[0] * size[1] * components, dtype=np.uint8)
    return rng.uniform(-4, 4, size[0] * size[1] * components).astype("f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(11)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    count = SAMPLES * BAND
    where = np.zeros((len(CONFIGURATIONS), count, 4), np.float32)
    for band, (size, _, _, _, _, _, _, lookup) in enumerate(CONFIGURATIONS):
        levels = level_count(size)
        if lookup == 0:
            where[band, :, 0], where[band, :, 1] = coordinates(rng, count), coordinates(rng, count)
            where[band, :, 2] = lods(rng, count, levels)
        else:
            where[band, :, 2] = rng.integers(-3, levels + 2, count)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["tex"].value = 1
    for band, (size, components, dtype, filter_, lod_range, (base, max_level), written, lookup) in \
            enumerate(CONFIGURATIONS):
        texture = ctx.texture(size, components, level_texels(rng, size, components, dtype).tobytes(), dtype=dtype)
        texture.build_mipmaps()                   # every level, then the base and max level asked for
        if (base, max_level) != (0, 1000):
            texture.build_mipmaps(base, max_level)
        if written:
            for level in range(1, int(np.minimum(level_count(size) - 1, max_level)) + 1):
                level_size = (int(np.maximum(1, size[0] >> level)), int(np.maximum(1, size[1] >> level)))
                texture.write(level_texels(rng, level_size, components, dtype).tobytes(), level=level)
        texture.filter = filter_
        texture.use(1)
        sampler = None
        if lod_range is not None:
            sampler = ctx.sampler(filter=filter_, min_lod=lod_range[0], max_lod=lod_range[1])
            sampler.use(1)
        prog["lookup"].value = lookup
        ctx.viewport = (0, band * BAND, SIZE[0], BAND)
        quad.render()
        if sampler is not None:
            sampler.clear(1)
    return fbo
