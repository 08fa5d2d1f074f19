"""The 32 bits of sampler3D lookups, one channel per pixel (floatBitsToUint into the four bytes): trilinear
filtering x, then y on two slices, then between them, with r wrapped like s and t and a level of detail with
an r term, as llvmpipe does it (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 4). Each band of rows
is one texture and sampler state: 'f1' (llvmpipe's 8-bit path with REPEAT and CLAMP_TO_EDGE on all three
axes, its float path with a border colour) and 'f4', non-power-of-two sizes, every filter with the same min
and mag image filter, built mipmaps. Lookups: textureLod, texture() (its quad's level of detail),
textureGrad, texture() with a bias, texelFetch and textureSize, and textureProj. One Python source: OpenGL
draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 2                 # lookups per row (4 pixels each), rows per configuration and lookup
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 0x2700, 0x2701
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2702, 0x2703


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, tex: sampler3D, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    smooth = where.xyz + where.w * vec3(gl_FragCoord.x, gl_FragCoord.y, gl_FragCoord.y - gl_FragCoord.x)
    if lookup == 0:
        c = textureLod(tex, where.xyz, where.w)
    elif lookup == 1:
        c = texture(tex, smooth)
    elif lookup == 2:
        c = textureGrad(tex, where.xyz, vec3(where.w, 0.5 * where.w, -where.w), vec3(-0.25, 2.0, 0.5) * where.w)
    elif lookup == 3:
        c = texture(tex, smooth, where.w * 40.0 - 1.0)
    elif lookup == 4:
        c = texelFetch(tex, ivec3(where.xyz * 8.0), int(where.w))
    elif lookup == 5:
        c = vec4(vec3(textureSize(tex, int(where.w))), 0.0)
    else:
        c = textureProj(tex, vec4(smooth, 1.0 + where.w * 100.0))
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (size, dtype, (min, mag) filter, wraps (x, y, z): True REPEAT, False CLAMP_TO_EDGE; or a sampler's border)
CONFIGURATIONS = [
    ((8, 8, 8), "f1", (NEAREST, NEAREST), (True, True, True)), ((8, 8, 4), "f1", (LINEAR, LINEAR), (False, True, False)),
    ((5, 3, 7), "f4", (LINEAR, LINEAR), (True, False, True)), ((5, 3, 7), "f1", (LINEAR, LINEAR), (True, True, True)),
    ((6, 4, 5), "f1", (LINEAR, LINEAR), (0.25, 0.5, 0.75, 1.0)),
    ((16, 16, 8), "f1", (LINEAR_MIPMAP_LINEAR, LINEAR), (True, True, True)),
    ((16, 8, 16), "f4", (LINEAR_MIPMAP_LINEAR, LINEAR), (False, False, False)),
    ((12, 20, 6), "f1", (NEAREST_MIPMAP_NEAREST, NEAREST), (True, False, True)),
    ((12, 20, 6), "f4", (NEAREST_MIPMAP_LINEAR, NEAREST), (1.0, 0.0, -2.0, 0.5)),
    ((8, 16, 4), "f1", (LINEAR_MIPMAP_NEAREST, LINEAR), (False, False, True)),
]
LOOKUPS = 7
SIZE = (SAMPLES * 4, BAND * LOOKUPS * len(CONFIGURATIONS))
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.5, -0.0, 1e30, 1e-40, 1.0], np.float32)


def coordinates(rng, count, lookup):
    where = rng.uniform(-0.5, 1.5, (count, 3)).astype(np.float32)
    special = rng.random((count, 3)) < 0.05
    where = np.where(special, rng.choice(SPECIAL, (count, 3)), where)
    scale = [rng.uniform(-1.5, 5.0, count), 10.0 ** rng.uniform(-4, -0.5, count), 10.0 ** rng.uniform(-3, 0, count),
             10.0 ** rng.uniform(-4, -1, count), rng.integers(-1, 4, count), rng.integers(-1, 6, count),
             10.0 ** rng.uniform(-4, -1, count)][lookup]
    if lookup == 4:
        where = rng.integers(-1, 18, (count, 3)) / 8.0
    return np.column_stack([where, scale]).astype(np.float32)


def texels(rng, size, dtype):
    count = size[0] * size[1] * size[2] * 4
    if dtype == "f1":
        return rng.integers(0, 256, count, dtype=np.uint8)
    return rng.uniform(-4, 4, count).astype("f4")


WHERE = None


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(29)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    where = np.zeros((SIZE[1], SAMPLES, 4), np.float32)
    for band in range(len(CONFIGURATIONS)):
        for lookup in range(LOOKUPS):
            first = (band * LOOKUPS + lookup) * BAND
            where[first:first + BAND] = coordinates(rng, BAND * SAMPLES, lookup).reshape(BAND, SAMPLES, 4)
    global WHERE
    WHERE = where
    coords = ctx.texture((SAMPLES, SIZE[1]), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["tex"].value = 1
    for band, (size, dtype, filter_, wrap) in enumerate(CONFIGURATIONS):
        volume = ctx.texture3d(size, 4, texels(rng, size, dtype).tobytes(), dtype=dtype)
        if filter_[0] not in (NEAREST, LINEAR):
            volume.build_mipmaps()
        volume.filter = filter_
        sampler = None
        if len(wrap) == 3:
            volume.repeat_x, volume.repeat_y, volume.repeat_z = wrap
        else:
            sampler = ctx.sampler(filter=filter_, border_color=wrap)
            sampler.use(1)
        volume.use(1)
        for lookup in range(LOOKUPS):
            prog["lookup"].value = lookup
            ctx.viewport = (0, (band * LOOKUPS + lookup) * BAND, SIZE[0], BAND)
            quad.render()
        if sampler is not None:
            sampler.clear(1)
    return fbo


def describe(x, y):
    """The configuration, lookup and coordinates of pixel (x, y): for looking into a difference."""
    band, lookup = y // (BAND * LOOKUPS), (y // BAND) % LOOKUPS
    return CONFIGURATIONS[band], lookup, WHERE[y - y % 2, x // 4]
