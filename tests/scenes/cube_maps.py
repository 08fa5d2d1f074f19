"""The 32 bits of cube-map lookups, one channel per pixel (floatBitsToUint into the four bytes): the face a
direction picks and the coordinates on it, seamless LINEAR filtering across the faces' edges (moderngl enables
GL_TEXTURE_CUBE_MAP_SEAMLESS), the level of detail from the direction's derivatives per pixel, as llvmpipe
does it (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 1). Each band of rows is one texture and
filter: 'f1' (NEAREST takes llvmpipe's 8-bit path, LINEAR its float path) and 'f4', sizes 8, 5 and 16,
built mipmaps. Lookups: textureLod at directions aimed at face centres, edges, corners and axis ties (with
NaN, infinities and zeros), one direction per 4x2 pixels; texture() on directions smooth across the quad;
textureGrad; texture() with a bias. llvmpipe takes the corner formula for a whole 4x2 vector when one pixel
of it filters across a cube corner, which the emulator does per pixel: the directions that vary across the
vector stay away from corners. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SAMPLES, BAND = 16, 4                 # lookups per row (4 pixels each), rows per configuration and lookup
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 0x2700, 0x2701
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2702, 0x2703


def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def fragment(gl_FragCoord: vec4, *, tex: samplerCube, coords: sampler2D, lookup: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0)
    smooth_direction = where.xyz + where.w * vec3(gl_FragCoord.x, gl_FragCoord.y, gl_FragCoord.x - gl_FragCoord.y)
    if lookup == 0:
        c = textureLod(tex, where.xyz, where.w)
    elif lookup == 1:
        c = texture(tex, smooth_direction)
    elif lookup == 2:
        c = textureGrad(tex, where.xyz, vec3(where.w, 0.5 * where.w, -where.w), vec3(0.25, -1.0, 2.0) * where.w)
    else:
        c = texture(tex, smooth_direction, where.w * 40.0 - 1.0)
    return pack(floatBitsToUint(c[pixel.x % 4]))


# (face size, dtype, (min, mag) filter)
CONFIGURATIONS = [
    (8, "f1", (NEAREST, NEAREST)), (8, "f1", (LINEAR, LINEAR)), (8, "f4", (LINEAR, LINEAR)),
    (5, "f4", (LINEAR, LINEAR)), (5, "f1", (NEAREST, NEAREST)),
    (16, "f1", (LINEAR_MIPMAP_LINEAR, LINEAR)), (16, "f4", (LINEAR_MIPMAP_LINEAR, LINEAR)),
    (16, "f1", (NEAREST_MIPMAP_NEAREST, NEAREST)), (16, "f1", (NEAREST_MIPMAP_LINEAR, NEAREST)),
    (16, "f4", (LINEAR_MIPMAP_NEAREST, LINEAR)), (12, "f4", (NEAREST_MIPMAP_LINEAR, NEAREST)),
]
LOOKUPS = 4
SIZE = (SAMPLES * 4, BAND * LOOKUPS * len(CONFIGURATIONS))
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e30, -1e-40], np.float32)


def directions(rng, count, size, corners):
    """Directions at random, at texel centres and edges near the faces' borders (and corners if `corners`), on
    axis ties (|x| = |y|), and with special components. Never a NaN t: with it llvmpipe's seamless filter reads
    outside the face (notes section 1.2)."""
    kind = rng.integers(0, 5, count)
    d = rng.uniform(-1, 1, (count, 3)).astype(np.float32)
    face_axis, sign = rng.integers(0, 3, count), rng.choice([-1.0, 1.0], count)
    near_edge = rng.choice([-1.0, 1.0], (count, 3)) * (1 - rng.integers(0, 3, (count, 3)) / (2.0 * size))
    edge = np.where(kind[:, None] == 1, near_edge, d)
    if not corners:                                   # one minor axis well inside the face
        edge[np.arange(count), (face_axis + 1) % 3] = rng.uniform(-0.5, 0.5, count)
    edge[np.arange(count), face_axis] = sign
    d = np.where((kind == 1)[:, None], edge, d)
    tie = d.copy()
    tie[:, 1] = np.abs(tie[:, 0]) * np.sign(tie[:, 1])
    d = np.where((kind == 2)[:, None], tie, d)
    special = (kind == 3)[:, None] & (rng.random((count, 3)) < 0.4)
    d = np.where(special, rng.choice(SPECIAL, (count, 3)), d)
    d[:, 1] = np.where(np.isnan(d[:, 1]), np.float32(0.25), d[:, 1])
    return d.astype(np.float32)


def face_texels(rng, size, dtype):
    if dtype == "f1":
        return rng.integers(0, 256, 6 * size * size * 4, dtype=np.uint8)
    return rng.uniform(-4, 4, 6 * size * size * 4).astype("f4")


WHERE = None


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(17)
    prog = program_pair(ctx, python=(vertex, fragment))
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    rows = SIZE[1]
    where = np.zeros((rows, SAMPLES, 4), np.float32)
    for band, (size, _, _) in enumerate(CONFIGURATIONS):
        for lookup in range(LOOKUPS):
            first = (band * LOOKUPS + lookup) * BAND
            count = BAND * SAMPLES
            # the lookups whose direction varies across 4x2 pixels meet no corner (see the module's doc)
            where[first:first + BAND, :, :3] = directions(rng, count, size, lookup in (0, 2)).reshape(BAND, SAMPLES, 3)
            scale = [rng.uniform(-1.5, 5.0, count), 10.0 ** rng.uniform(-4, -1, count),
                     10.0 ** rng.uniform(-3, 0, count), 10.0 ** rng.uniform(-4, -1, count)][lookup]
            where[first:first + BAND, :, 3] = scale.reshape(BAND, SAMPLES)
    global WHERE
    WHERE = where
    coords = ctx.texture((SAMPLES, rows), 4, where.tobytes(), dtype="f4")
    coords.filter = (NEAREST, NEAREST)
    coords.use(0)
    prog["coords"].value = 0
    prog["tex"].value = 1
    for band, (size, dtype, filter_) in enumerate(CONFIGURATIONS):
        cube = ctx.texture_cube((size, size), 4, face_texels(rng, size, dtype).tobytes(), dtype=dtype)
        if filter_[0] not in (NEAREST, LINEAR):
            cube.build_mipmaps()
        cube.filter = filter_
        cube.use(1)
        for lookup in range(LOOKUPS):
            prog["lookup"].value = lookup
            ctx.viewport = (0, (band * LOOKUPS + lookup) * BAND, SIZE[0], BAND)
            quad.render()
    return fbo


def describe(x, y):
    band, lookup = y // (BAND * LOOKUPS), (y // BAND) % LOOKUPS
    return CONFIGURATIONS[band], lookup, WHERE[y - y % 2, x // 4]
