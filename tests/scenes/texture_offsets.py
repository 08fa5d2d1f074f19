"""The 32 bits of the texel-offset lookups (GLSL 3.30 section 8.7's *Offset functions), one channel per pixel
(floatBitsToUint into the four bytes): the offset, in texels of each level read, enters each wrap where
llvmpipe adds it: an int add after the floor for REPEAT on powers of two and for the border, a float add
for CLAMP_TO_EDGE and LINEAR, offset / size for REPEAT on other sizes; the level of detail ignores it
(notes/llvmpipe-texel-offsets.md). Bands: sampler2D 'f1' (8-bit path) and 'f4' with every wrap and filter
and built mipmaps, through textureOffset (with and without a bias), textureLodOffset, textureGradOffset,
textureProjOffset, textureProjLodOffset, textureProjGradOffset and texelFetchOffset; then sampler2DArray,
sampler3D, sampler2DShadow and isampler2D through textureLodOffset and texelFetchOffset. Offsets: a small one
(a module constant), GL's limits -32 and 31, and one beyond them (Mesa does not check). One Python source:
OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 2
NEAREST, LINEAR = 0x2600, 0x2601
LINEAR_MIPMAP_LINEAR, NEAREST_MIPMAP_NEAREST = 0x2703, 0x2700
SMALL = ivec2(1, -2)


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def lookup_2d(tex: sampler2D, where: vec4, lookup: int, large: bool) -> vec4:
    if lookup == 0:
        return textureOffset(tex, where.xy, ivec2(-32, 31)) if large else textureOffset(tex, where.xy, SMALL)
    if lookup == 1:
        bias = where.z * 4.0 - 1.0
        return textureOffset(tex, where.xy, ivec2(31, -32), bias) if large else textureOffset(tex, where.xy, SMALL, bias)
    if lookup == 2:
        return textureLodOffset(tex, where.xy, where.w, ivec2(100, -1000)) if large else \
            textureLodOffset(tex, where.xy, where.w, SMALL)
    if lookup == 3:
        return textureGradOffset(tex, where.xy, vec2(where.w, 0.0), vec2(0.0, where.z), ivec2(-5, 7))
    if lookup == 4:
        return textureProjOffset(tex, where.xyz, ivec2(3, 3))
    if lookup == 5:
        return textureProjLodOffset(tex, where, where.w, ivec2(-2, 1))
    if lookup == 6:
        return textureProjGradOffset(tex, where.xyw, vec2(where.z, 0.0), vec2(0.0, where.z), ivec2(2, -3))
    return texelFetchOffset(tex, ivec2(where.xy * 16.0), int(where.w), ivec2(-3, 5))


def fragment(gl_FragCoord: vec4, *, tex: sampler2D, coords: sampler2D, lookup: int, large: bool) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    moving = where + vec4(0.001 * gl_FragCoord.xy, 0.0, 0.0)     # smooth across the quad: a level of detail
    c = lookup_2d(tex, moving if lookup < 2 else where, lookup, large)
    return pack(floatBitsToUint(c[pixel.x % 4]))


def fragment_others(gl_FragCoord: vec4, *, layers: sampler2DArray, volume: sampler3D, shadow: sampler2DShadow,
                    integers: isampler2D, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    if lookup == 0:
        c = textureLodOffset(layers, where.xyz * vec3(1.0, 1.0, 4.0), where.w, ivec2(-7, 2))
    elif lookup == 1:
        c = texelFetchOffset(layers, ivec3(ivec2(where.xy * 8.0), int(where.z * 4.0)), 0, ivec2(1, -1))
    elif lookup == 2:
        c = textureLodOffset(volume, where.xyz, where.w, ivec3(2, -1, 3))
    elif lookup == 3:
        c = texelFetchOffset(volume, ivec3(where.xyz * 8.0), 0, ivec3(-1, 2, -2))
    elif lookup == 4:
        c = vec4(textureLodOffset(shadow, where.xyz, 0.0, ivec2(1, 1)))
    elif lookup == 5:
        c = vec4(textureProjOffset(shadow, vec4(where.xyz, 1.0 + where.w), ivec2(-1, 2)))
    else:
        c = intBitsToFloat(textureLodOffset(integers, where.xy, 0.0, ivec2(5, -6)))
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (size, dtype, filter, wrap: True REPEAT, False CLAMP_TO_EDGE, or a sampler's border colour)
CONFIGURATIONS = [
    ((8, 8), "f1", LINEAR, True), ((8, 8), "f1", NEAREST, False), ((5, 3), "f1", LINEAR, True),
    ((5, 3), "f1", NEAREST, True), ((16, 16), "f1", LINEAR_MIPMAP_LINEAR, True),
    ((6, 10), "f1", LINEAR, False), ((8, 4), "f4", LINEAR, True), ((7, 7), "f4", NEAREST, True),
    ((7, 7), "f4", LINEAR, False), ((8, 8), "f4", LINEAR, (0.25, 0.5, 0.75, 1.0)),
    ((8, 8), "f4", NEAREST, (1.0, 0.0, 0.5, 0.25)), ((32, 16), "f4", NEAREST_MIPMAP_NEAREST, False),
    ((1, 7), "f1", NEAREST, True),
]
LOOKUPS, OTHER_LOOKUPS = 8, 7
ROWS_2D = BAND * LOOKUPS * 2 * len(CONFIGURATIONS)
SIZE = (SAMPLES * 4, ROWS_2D + BAND * OTHER_LOOKUPS)
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e30, -4e-9, 1e-40], np.float32)


def coordinates(rng, count):
    where = np.column_stack([rng.uniform(-0.6, 1.6, (count, 2)), rng.uniform(0.2, 1.8, count),
                             rng.uniform(-1.0, 4.0, count)]).astype(np.float32)
    edges = rng.random(count) < 0.3
    where[edges, :2] = (rng.integers(-4, 36, (int(edges.sum()), 2)) / 32.0).astype(np.float32)
    special = rng.random((count, 4)) < 0.04
    return np.where(special, rng.choice(SPECIAL, (count, 4)), where).astype(np.float32)


def texels(rng, count, dtype):
    return rng.integers(0, 256, count, dtype=np.uint8) if dtype == "f1" else rng.uniform(-4, 4, count).astype("f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(37)
    where = coordinates(rng, SIZE[1] * SAMPLES).reshape(SIZE[1], SAMPLES, 4)
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    prog["coords"].value, prog["tex"].value = 0, 1
    row = 0
    for size, dtype, filter_, wrap in CONFIGURATIONS:
        texture = ctx.texture(size, 4, texels(rng, size[0] * size[1] * 4, dtype).tobytes(), dtype=dtype)
        if filter_ in (LINEAR_MIPMAP_LINEAR, NEAREST_MIPMAP_NEAREST):
            texture.build_mipmaps()
        texture.filter = (filter_, LINEAR if filter_ == LINEAR_MIPMAP_LINEAR else NEAREST if filter_ != LINEAR
                          else LINEAR)
        sampler = None
        if isinstance(wrap, bool):
            texture.repeat_x = texture.repeat_y = wrap
        else:
            sampler = ctx.sampler(filter=texture.filter, border_color=wrap)
            sampler.use(1)
        texture.use(1)
        for lookup in range(LOOKUPS):
            for large in (False, True):
                prog["lookup"].value, prog["large"].value = lookup, large
                ctx.viewport = (0, row, SIZE[0], BAND)
                quad.render()
                row += BAND
        if sampler is not None:
            sampler.clear(1)
    others = program_pair(ctx, python=(vertex, fragment_others))
    quad = ctx.vertex_array(others, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    layers = ctx.texture_array((8, 8, 4), 4, texels(rng, 8 * 8 * 4 * 4, "f1").tobytes())
    volume = ctx.texture3d((8, 4, 8), 4, texels(rng, 8 * 4 * 8 * 4, "f4").tobytes(), dtype="f4")
    volume.repeat_y = False
    shadow = ctx.depth_texture((8, 8), rng.random(64).astype("f4").tobytes())
    integers = ctx.texture((8, 8), 4, rng.integers(-2 ** 31, 2 ** 31, 256).astype("i4").tobytes(), dtype="i4")
    for unit, (name, texture) in enumerate((("layers", layers), ("volume", volume), ("shadow", shadow),
                                            ("integers", integers)), start=1):
        texture.use(unit)
        others[name].value = unit
    others["coords"].value = 0
    for lookup in range(OTHER_LOOKUPS):
        others["lookup"].value = lookup
        ctx.viewport = (0, row, SIZE[0], BAND)
        quad.render()
        row += BAND
    return fbo
