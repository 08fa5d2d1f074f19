"""The 32 bits of sampler2DShadow lookups on depth textures, one per pixel (floatBitsToUint into the four
bytes): the Z24 texels (float32 depths truncated to 24 bits on upload, read as z * float32(1/16777215)), the
reference clamped to [0, 1] (NaN gives 1), each tap compared `reference FUNC texel` and, with LINEAR, the
passing taps weighed, as llvmpipe does it (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 2). Each
band of rows is one comparison (all eight of moderngl's), filter and wrap, on four sizes. Lookups: texture(),
textureProj (1 / q, then the reference too), textureLod, textureGrad, and a sampler2D reading the depths
(compare_func ''). One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 2                 # lookups per row (4 pixels each), rows per configuration and lookup
NEAREST, LINEAR = 0x2600, 0x2601


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, shadow: sampler2DShadow, depths: sampler2D, coords: sampler2D,
             lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    if lookup == 0:
        c = vec4(texture(shadow, where.xyz))
    elif lookup == 1:
        c = vec4(textureProj(shadow, where))
    elif lookup == 2:
        c = vec4(textureLod(shadow, where.xyz, where.w))
    elif lookup == 3:
        c = vec4(textureGrad(shadow, where.xyz, vec2(where.w, 0.0), vec2(0.0, where.w)))
    else:
        c = texture(depths, where.xy)
    return pack(floatBitsToUint(c[pixel.x % 4]))


COMPARISONS = ("<=", "<", ">=", ">", "==", "!=", "0", "1")
# (size, comparison, filter, repeat)
CONFIGURATIONS = [(size, comparison, filter_, repeat)
                  for k, comparison in enumerate(COMPARISONS) for filter_ in (NEAREST, LINEAR)
                  for size, repeat in [(((8, 8), (5, 3), (16, 7), (1, 4))[(k + filter_) % 4], k % 2 == 0)]]
LOOKUPS = 5
SIZE = (SAMPLES * 4, BAND * LOOKUPS * len(CONFIGURATIONS))
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1.0, 1e-40, 1e30], np.float32)


def depths(rng, size):
    """Depths in [0, 1], on and beside k / 16777215, and outside [0, 1] (clamped on upload), NaN (0)."""
    count = size[0] * size[1]
    values = rng.random(count).astype(np.float32)
    on_steps = rng.random(count) < 0.3
    steps = rng.integers(0, 1 << 24, count) / np.float64(16777215.0)
    values[on_steps] = (steps[on_steps] + rng.choice([-1e-9, 0, 1e-9], int(on_steps.sum()))).astype(np.float32)
    special = rng.random(count) < 0.05
    values[special] = rng.choice(np.array([np.nan, np.inf, -1.0, 2.0, -0.0], np.float32), int(special.sum()))
    return values


def coordinates(rng, count, texels):
    where = np.column_stack([rng.uniform(-0.3, 1.3, (count, 2)), rng.choice(texels, count),
                             rng.uniform(0.5, 2.0, count)]).astype(np.float32)
    nudged = rng.random(count) < 0.5
    where[nudged, 2] = np.nextafter(where[nudged, 2], rng.choice([-np.inf, np.inf], int(nudged.sum())))
    random_reference = rng.random(count) < 0.3
    where[random_reference, 2] = rng.uniform(-0.2, 1.2, int(random_reference.sum()))
    special = rng.random((count, 4)) < 0.04
    return np.where(special, rng.choice(SPECIAL, (count, 4)), where).astype(np.float32)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(31)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    where = np.zeros((SIZE[1], SAMPLES, 4), np.float32)
    textures = []
    for band, (size, _, _, _) in enumerate(CONFIGURATIONS):
        values = depths(rng, size)
        textures.append(values)
        # the references: the texels as the shader reads them, and beside them
        texels = (np.clip(np.nan_to_num(values, nan=0.0), 0, 1) * np.float32(16777215.0)).astype(np.uint32)
        readback = (texels.astype(np.float32) * np.float32(1 / 16777215.0)).astype(np.float32)
        for lookup in range(LOOKUPS):
            first = (band * LOOKUPS + lookup) * BAND
            where[first:first + BAND] = coordinates(rng, BAND * SAMPLES, readback).reshape(BAND, SAMPLES, 4)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["shadow"].value = 1
    prog["depths"].value = 2
    for band, (size, comparison, filter_, repeat) in enumerate(CONFIGURATIONS):
        shadow = ctx.depth_texture(size, textures[band].tobytes())
        shadow.compare_func = comparison
        shadow.filter = (filter_, filter_)
        shadow.repeat_x = shadow.repeat_y = repeat
        shadow.use(1)
        plain = ctx.depth_texture(size, textures[band].tobytes())
        plain.compare_func = ""
        plain.filter = (filter_, filter_)
        plain.use(2)
        for lookup in range(LOOKUPS):
            prog["lookup"].value = lookup
            ctx.viewport = (0, (band * LOOKUPS + lookup) * BAND, SIZE[0], BAND)
            quad.render()
    return fbo
