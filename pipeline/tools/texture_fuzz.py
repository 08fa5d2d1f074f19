"""`python -m pipeline fuzz-textures --cases N --seed S`: random textures, states and lookups, bit for bit.

Each case is a random 2D texture (1x1 to 70x70, power-of-two sides and others, every dtype: f1 f2 f4 u1 u2
u4 i1 i2 i4, 1 to 4 components; random texels: any byte, or finite floats with +-0 and denormals;
build_mipmaps on float textures, with a base and max level, its levels sometimes overwritten with random
texels; a swizzle), a random state (every (min, mag) filter pair moderngl takes, the incomplete ones too,
repeat_x/repeat_y, sometimes a Sampler with its own filter, wraps, border colour and min/max lods, sometimes
a unit with no texture) and four bands of lookups, 32x8 pixels each:

  perspective  texture() of a perspective-projected quad's coordinates (levels of detail vary over it)
  coordinates  texture() of coordinates read from an 'f4' texture (uniform in [-3, 3], texel centres and
               edges, the 8-bit path's rounding ties, NaN, infinities, huge values, denormals)
  lod          textureLod() with such coordinates and random lods (NaN, infinities, negative, past the
               last level, on the .5 and whole-number ties)
  fetch        texelFetch() at random texels and lods, in and out of range, and textureSize()

Each pixel holds the 32 bits of one channel of one lookup (floatBitsToUint into its four bytes; channel
x % 4), so a difference in the last bit shows. --per-program cases share a framebuffer, one above the other;
each band is one draw. The emulator (compiled), the emulator in debug mode (every --debug-every'th case) and
llvmpipe (the shaders' GLSL translation) draw them. States the emulator refuses (pipeline.Error: different
min and mag image filters with textureLod, or with texture() on llvmpipe's float path) are counted as
refused, never as differences. For each case that differs the report gives the texture and state, how many
lookups differ and one of them, and --out gets a scene reproducing it (`python -m pipeline compare FILE`).

Cases are seeded by (seed, index): case i of seed S is the same whatever --cases and --per-program are,
though its place in the framebuffer (so its rasterisation) follows --per-program.
Exit codes: 0 no difference, 1 differences, 2 error.
"""
from __future__ import annotations

import base64
import json
import traceback
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

CASE_SIZE = 32                        # pixels per side of a case
BAND_ROWS = 8                         # rows per band of lookups
BANDS = ("perspective", "coordinates", "lod", "fetch")
LOOKUPS_PER_ROW = CASE_SIZE // 4      # a coordinate-driven lookup takes 4 pixels, one per channel
# lookups per band: the perspective band's pixels are a lookup each (showing channel x % 4)
LOOKUPS_PER_BAND = (CASE_SIZE * BAND_ROWS,) + (LOOKUPS_PER_ROW * BAND_ROWS,) * 3
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST, NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = range(0x2700, 0x2704)
FILTER_NAMES = {NEAREST: "NEAREST", LINEAR: "LINEAR", NEAREST_MIPMAP_NEAREST: "NEAREST_MIPMAP_NEAREST",
                LINEAR_MIPMAP_NEAREST: "LINEAR_MIPMAP_NEAREST", NEAREST_MIPMAP_LINEAR: "NEAREST_MIPMAP_LINEAR",
                LINEAR_MIPMAP_LINEAR: "LINEAR_MIPMAP_LINEAR"}
IMAGE_FILTERS = (NEAREST, LINEAR)
MIPMAP_FILTERS = (NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST, NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR)
IMAGE_FILTER_OF = {NEAREST: NEAREST, LINEAR: LINEAR, NEAREST_MIPMAP_NEAREST: NEAREST,
                   LINEAR_MIPMAP_NEAREST: LINEAR, NEAREST_MIPMAP_LINEAR: NEAREST, LINEAR_MIPMAP_LINEAR: LINEAR}
FLOAT_DTYPES = ("f1", "f2", "f4")
DTYPES = FLOAT_DTYPES + ("u1", "u2", "u4", "i1", "i2", "i4")
SAMPLER_KINDS = {"f": 0, "i": 1, "u": 2}   # the shaders' `kind`: sampler2D, isampler2D, usampler2D
# texture units: the coordinates, the case's texture, integer textures for the sampler uniforms a case does
# not read (each uniform must read a texture of its type), and one left empty
COORDS_UNIT, CASE_UNIT, INT_UNIT, UINT_UNIT, EMPTY_UNIT = range(5)
SPECIAL_COORDINATES = np.array([np.nan, np.inf, -np.inf, 1e30, -1e30, 3e9, -3e9, 1e-40, -1e-40, -1e-9, 0.0, -0.0,
                                1.0, -1.0, 0.5, 2.0 ** 24], np.float32)
SPECIAL_LODS = np.array([np.nan, np.inf, -np.inf, 1e10, -1e10, 3e9, -0.0, 0.0, 1e-40, -1e-40, 2147483520.0,
                         -2147483520.0], np.float32)
# texelFetch and textureSize take ints: only floats whose conversion GLSL defines
SPECIAL_TEXELS = np.array([2147483520.0, -2147483520.0, 2.0 ** 24, -2.0 ** 24, 1000.0, -1000.0], np.float32)
BORDER_VALUES = (0.0, -0.0, 1.0, -1.0, 0.5, 0.25, 0.3333, 1.5, -2.5, 300.0, -300.0, 1e9, 1e30, 1e-40, 7.0)
LOD_LIMITS = (-1000.0, -2.0, -0.5, 0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.25, 4.0, 7.0, 1000.0)

SHADERS = '''"""The texture fuzzer's shaders (pipeline/tools/texture_fuzz.py). Each pixel shows the 32 bits of channel
x % 4 of one lookup; `kind` picks the sampler uniform read (0 sampler2D, 1 isampler2D, 2 usampler2D)."""
from pipeline.glsl import *


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def perspective_vertex(in_pos: vec4, in_uv: vec2) -> {"v_uv": vec2}:
    return in_pos, in_uv


def plain_vertex(in_pos: vec4) -> {}:
    return in_pos


def implicit_fragment(v_uv: vec2, gl_FragCoord: vec4, *, tex: sampler2D, itex: isampler2D, utex: usampler2D,
                      coords: sampler2D, kind: int, from_coords: bool) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    uv = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0).xy if from_coords else v_uv
    if kind == 0:
        c = floatBitsToUint(texture(tex, uv))
    elif kind == 1:
        c = uvec4(texture(itex, uv))
    else:
        c = texture(utex, uv)
    return pack(c[pixel.x % 4])


def explicit_fragment(gl_FragCoord: vec4, *, tex: sampler2D, itex: isampler2D, utex: usampler2D,
                      coords: sampler2D, kind: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)
    if kind == 0:
        c = floatBitsToUint(textureLod(tex, where.xy, where.z))
    elif kind == 1:
        c = uvec4(textureLod(itex, where.xy, where.z))
    else:
        c = textureLod(utex, where.xy, where.z)
    return pack(c[pixel.x % 4])


def fetch_fragment(gl_FragCoord: vec4, *, tex: sampler2D, itex: isampler2D, utex: usampler2D, coords: sampler2D,
                   kind: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    where = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)
    # textureSize: llvmpipe takes the lod of the first pixel of a 4x2 group for all 8, so one lod per group
    group_lod = int(texelFetch(coords, ivec2(pixel.x // 4, pixel.y - pixel.y % 2), 0).z)
    texel = ivec2(where.xy)
    lod = int(where.z)
    if where.w > 0.0:
        if kind == 0:
            size = ivec4(textureSize(tex, group_lod), textureSize(tex, group_lod + 1))
        elif kind == 1:
            size = ivec4(textureSize(itex, group_lod), textureSize(itex, group_lod + 1))
        else:
            size = ivec4(textureSize(utex, group_lod), textureSize(utex, group_lod + 1))
        c = uvec4(size)
    elif kind == 0:
        c = floatBitsToUint(texelFetch(tex, texel, lod))
    elif kind == 1:
        c = uvec4(texelFetch(itex, texel, lod))
    else:
        c = texelFetch(utex, texel, lod)
    return pack(c[pixel.x % 4])
'''


@dataclass(frozen=True)
class Case:
    """One texture, its state and its lookups. levels: level 0's texels, then those written over levels 1, 2...
    after build_mipmaps; mipmaps: None or build_mipmaps' (base, max_level); sampler: None or a dict of filter,
    repeat, border (None or the colour) and lods (None or (min_lod, max_lod)); corners: the perspective quad's
    four vertices (x, y, z, w, u, v); coordinates: (CASE_SIZE rows, LOOKUPS_PER_ROW, 4) float32 read by the
    coordinate-driven bands; bands: the BANDS indexes drawn."""
    seed: int
    index: int
    dtype: str
    components: int
    size: tuple
    levels: tuple
    mipmaps: tuple | None
    filter: tuple
    repeat: tuple
    swizzle: str
    sampler: dict | None
    no_texture: bool
    corners: np.ndarray
    coordinates: np.ndarray
    bands: tuple = (0, 1, 2, 3)

    @property
    def sampler_kind(self):
        return SAMPLER_KINDS[self.dtype[0]]

    def describe(self):
        """The texture and its state, in words."""
        def filters(pair):
            return f"({FILTER_NAMES[pair[0]]}, {FILTER_NAMES[pair[1]]})"
        if self.no_texture:
            text = f"no texture on the unit ({('sampler2D', 'isampler2D', 'usampler2D')[self.sampler_kind]})"
        else:
            text = f"{self.dtype} {self.size[0]}x{self.size[1]} with {self.components} components"
            if self.mipmaps is not None:
                written = f", levels 1-{len(self.levels) - 1} written" if len(self.levels) > 1 else ""
                text += f", build_mipmaps{tuple(self.mipmaps)}{written}"
            text += f", filter {filters(self.filter)}, repeat {tuple(self.repeat)}, swizzle {self.swizzle!r}"
        if self.sampler is not None:
            s = self.sampler
            text += f"; sampler filter {filters(s['filter'])}, repeat {tuple(s['repeat'])}"
            if s["border"] is not None:
                text += f", border {tuple(s['border'])}"
            if s["lods"] is not None:
                text += f", lods {tuple(s['lods'])}"
        return text

    def to_json(self):
        fields = asdict(self)
        fields["levels"] = [base64.b64encode(level).decode() for level in self.levels]
        for name in ("corners", "coordinates"):
            fields[name] = base64.b64encode(getattr(self, name).astype("<f4").tobytes()).decode()
        return json.dumps(fields)

    @staticmethod
    def from_json(text):
        fields = json.loads(text)
        fields["levels"] = tuple(base64.b64decode(level) for level in fields["levels"])
        fields["corners"] = np.frombuffer(base64.b64decode(fields["corners"]), "<f4").reshape(4, 6)
        fields["coordinates"] = np.frombuffer(base64.b64decode(fields["coordinates"]), "<f4").reshape(
            CASE_SIZE, LOOKUPS_PER_ROW, 4)
        for name in ("size", "mipmaps", "filter", "repeat", "bands"):
            fields[name] = None if fields[name] is None else tuple(fields[name])
        if fields["sampler"] is not None:
            fields["sampler"] = {k: None if v is None else tuple(v) for k, v in fields["sampler"].items()}
        return Case(**fields)


# --- random cases ---

def level_count(size):
    return max(size).bit_length()


def _side(rng):
    return int(2 ** rng.integers(0, 7)) if rng.random() < 0.4 else int(rng.integers(1, 71))


def _float_texels(rng, count, dtype):
    """Finite floats: mostly in [-4, 4], some of any exponent, denormals and +-0."""
    bits, mantissa_bits, unsigned = (16, 10, np.uint16) if dtype == "f2" else (32, 23, np.uint32)
    sign = rng.integers(0, 2, count, dtype=np.uint64) << np.uint64(bits - 1)
    mantissa = rng.integers(0, 1 << mantissa_bits, count, dtype=np.uint64)
    largest_finite_exponent = (1 << (bits - 1 - mantissa_bits)) - 2
    exponent = rng.integers(0, largest_finite_exponent + 1, count, dtype=np.uint64) << np.uint64(mantissa_bits)
    float_type = np.float16 if dtype == "f2" else np.float32
    choices = [rng.uniform(-4, 4, count).astype(float_type),
               (sign | exponent | mantissa).astype(unsigned).view(float_type),
               (sign | mantissa).astype(unsigned).view(float_type),
               sign.astype(unsigned).view(float_type)]
    return np.choose(rng.choice(4, count, p=[0.7, 0.15, 0.1, 0.05]), choices)


def level_texels(rng, size, components, dtype):
    count = size[0] * size[1] * components
    if dtype in ("f2", "f4"):
        return _float_texels(rng, count, dtype).tobytes()
    return rng.integers(0, 256, count * int(dtype[1]), dtype=np.uint8).tobytes()


def random_filter(rng, dtype, mipmapped):
    """A (min, mag) pair: integer textures mostly NEAREST (anything else makes them incomplete), mipmap min
    filters mostly on mipmapped textures, the mag filter mostly the min filter's image filter (llvmpipe's float
    path picks between different ones for 8 pixels at once, which the emulator refuses)."""
    if dtype[0] != "f" and rng.random() < 0.7:
        return NEAREST, NEAREST
    choices = MIPMAP_FILTERS if mipmapped and rng.random() < 0.7 else IMAGE_FILTERS + MIPMAP_FILTERS
    minify = int(rng.choice(choices))
    magnify = IMAGE_FILTER_OF[minify] if rng.random() < 0.75 else int(rng.choice(IMAGE_FILTERS))
    return minify, magnify


def _axis_coordinates(rng, count, side):
    """Along an axis of `side` texels: uniform in [-3, 3], texel centres and edges, the 8-bit path's rounding
    ties (1/512 of a texel), specials."""
    texel = rng.integers(-2 * side, 3 * side + 1, count)
    choices = [rng.uniform(-3, 3, count), (texel + 0.5) / side, texel / side,
               (rng.integers(-600, 600, count) + 0.5) / (256.0 * side), rng.choice(SPECIAL_COORDINATES, count)]
    return np.choose(rng.choice(5, count, p=[0.35, 0.15, 0.15, 0.2, 0.15]), choices).astype(np.float32)


def _lods(rng, count, levels):
    """From -2 to past the last level, on the .5 and whole-number ties, specials."""
    values = rng.uniform(-2, levels + 1.5, count)
    values = np.where(rng.random(count) < 0.3, np.round(values * 2) / 2, values)
    values = np.where(rng.random(count) < 0.1, np.round(values), values).astype(np.float32)
    special = rng.random(count) < 0.12
    values[special] = rng.choice(SPECIAL_LODS, int(special.sum()))
    return values


def _texels_and_lods(rng, count, size, levels):
    """texelFetch's texel (in and out of each level) and lod, or (w = 1) textureSize's lod."""
    columns = [rng.integers(-3, side + 3, count).astype(np.float32) for side in size]
    columns.append(rng.integers(-2, levels + 2, count).astype(np.float32))
    for column in columns:
        special = rng.random(count) < 0.05
        column[special] = rng.choice(SPECIAL_TEXELS, int(special.sum()))
    columns.append((rng.random(count) < 0.3).astype(np.float32))
    return np.stack(columns, axis=1)


def _perspective_corners(rng):
    """A quad over the band, each corner at its own w (so its coordinates are perspective-correct and their
    derivatives vary) with random coordinates spanning 1/32 to 16 units."""
    w = 2.0 ** rng.uniform(-2, 2, 4)
    uv = rng.uniform(-2, 2, 2) + 2.0 ** rng.uniform(-5, 4) * rng.normal(size=(4, 2))
    corners = ((-1, -1), (1, -1), (1, 1), (-1, 1))
    return np.array([(x * wk, y * wk, 0.0, wk, u, v) for (x, y), wk, (u, v) in zip(corners, w, uv)], np.float32)


def _coordinates(rng, size, levels):
    """The coordinate-driven bands' inputs: (rows, lookups, (s, t, lod or texel, w))."""
    rows = np.zeros((CASE_SIZE, LOOKUPS_PER_ROW, 4), np.float32)
    count = BAND_ROWS * LOOKUPS_PER_ROW
    for band in (1, 2):
        block = rows[band * BAND_ROWS:(band + 1) * BAND_ROWS]
        block[..., 0] = _axis_coordinates(rng, count, size[0]).reshape(BAND_ROWS, -1)
        block[..., 1] = _axis_coordinates(rng, count, size[1]).reshape(BAND_ROWS, -1)
    if rng.random() < 0.5:      # texture()'s rows in pairs a small step apart: moderate levels of detail
        step = 2.0 ** rng.uniform(-4, 3) / np.array(size, np.float32) * rng.choice([-1, 1], 2)
        pairs = rows[BAND_ROWS:2 * BAND_ROWS]
        pairs[1::2, :, :2] = pairs[0::2, :, :2] + step.astype(np.float32)
    rows[2 * BAND_ROWS:3 * BAND_ROWS, :, 2] = _lods(rng, count, levels).reshape(BAND_ROWS, -1)
    rows[3 * BAND_ROWS:] = _texels_and_lods(rng, count, size, levels).reshape(BAND_ROWS, LOOKUPS_PER_ROW, 4)
    return rows


def random_case(seed, index):
    """Case `index` of `seed`: the same whatever the campaign's size."""
    rng = np.random.default_rng([seed, index])
    dtype = str(rng.choice(DTYPES))
    components = int(rng.integers(1, 5))
    size = (_side(rng), _side(rng))
    levels = (level_texels(rng, size, components, dtype),)
    mipmaps = None
    if dtype in FLOAT_DTYPES and rng.random() < 0.55:    # glGenerateMipmap refuses integer textures
        mipmaps = (0, 1000)
        if rng.random() < 0.25:
            base = int(rng.integers(0, level_count(size)))
            mipmaps = (base, int(rng.choice([1000, base + int(rng.integers(0, 3))])))
        if rng.random() < 0.5:
            last = min(level_count(size) - 1, mipmaps[1])
            levels += tuple(level_texels(rng, (max(1, size[0] >> k), max(1, size[1] >> k)), components, dtype)
                            for k in range(1, last + 1))
    filter_ = random_filter(rng, dtype, mipmaps is not None)
    swizzle = "RGBA" if rng.random() < 0.5 else "".join(rng.choice(list("RGBA01"), 4))
    no_texture = bool(rng.random() < 0.05)
    sampler = None
    if rng.random() < 0.35:
        border = tuple(float(v) for v in rng.choice(BORDER_VALUES, 4)) if rng.random() < 0.5 else None
        sampler_filter = random_filter(rng, dtype, mipmaps is not None)
        if dtype[0] != "f" and border is not None:
            if no_texture:
                border = None
            else:           # an incomplete integer texture with a border goes through Mesa's float path:
                sampler_filter = (NEAREST, NEAREST)    # not emulated (pipeline.Error), so keep it complete
        lods = tuple(sorted(float(v) for v in rng.choice(LOD_LIMITS, 2))) if rng.random() < 0.6 else None
        sampler = {"filter": sampler_filter, "repeat": (bool(rng.random() < 0.5), bool(rng.random() < 0.5)),
                   "border": border, "lods": lods}
    repeat = (bool(rng.random() < 0.5), bool(rng.random() < 0.5))
    return Case(seed, index, dtype, components, size, levels, mipmaps, filter_, repeat, swizzle, sampler,
                no_texture, _perspective_corners(rng), _coordinates(rng, size, level_count(size)))


# --- drawing ---

FULL_SCREEN = np.array([(-1, -1, 0, 1, 0, 0), (1, -1, 0, 1, 0, 0), (1, 1, 0, 1, 0, 0),
                        (-1, -1, 0, 1, 0, 0), (1, 1, 0, 1, 0, 0), (-1, 1, 0, 1, 0, 0)], np.float32)


def shader_module(folder):
    """The shaders, written into `folder` and imported (the emulator reads their source)."""
    from .scene import load_module
    path = Path(folder) / "texture_fuzz_shaders.py"
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.is_file() or path.read_text() != SHADERS:
        path.write_text(SHADERS)
    return load_module(path)


class Programs:
    """The three programs on one context (texture() with an implicit lod, textureLod, and texelFetch with
    textureSize: separate, because the emulator refuses a state for any program that calls textureLod, or
    texture() on the float path, when the min and mag image filters differ) and their full-screen quads."""

    def __init__(self, ctx, shaders):
        from .scene import program_pair
        self.ctx = ctx
        self.implicit = program_pair(ctx, python=(shaders.perspective_vertex, shaders.implicit_fragment))
        self.explicit = program_pair(ctx, python=(shaders.plain_vertex, shaders.explicit_fragment))
        self.fetch = program_pair(ctx, python=(shaders.plain_vertex, shaders.fetch_fragment))
        quad = ctx.buffer(FULL_SCREEN.tobytes())
        self.quads = {1: ctx.vertex_array(self.implicit, [(quad, "4f 2f", "in_pos", "in_uv")]),
                      2: ctx.vertex_array(self.explicit, [(quad, "4f 8x", "in_pos")]),
                      3: ctx.vertex_array(self.fetch, [(quad, "4f 8x", "in_pos")])}


def _make_texture(ctx, case):
    texture = ctx.texture(case.size, case.components, case.levels[0], dtype=case.dtype)
    if case.mipmaps is not None:
        texture.build_mipmaps()             # every level, then the base and max level asked for
        if tuple(case.mipmaps) != (0, 1000):
            texture.build_mipmaps(*case.mipmaps)
        for level, texels in enumerate(case.levels[1:], start=1):
            texture.write(texels, level=level)
    texture.filter = tuple(case.filter)
    texture.repeat_x, texture.repeat_y = case.repeat
    texture.swizzle = case.swizzle
    return texture


def _make_sampler(ctx, settings):
    lods = settings["lods"] or (-1000.0, 1000.0)
    return ctx.sampler(filter=tuple(settings["filter"]), repeat_x=settings["repeat"][0],
                       repeat_y=settings["repeat"][1], border_color=settings["border"], min_lod=lods[0],
                       max_lod=lods[1])


def _draw_case(ctx, programs, case, slot, skip):
    """Draws the case's bands in its slot; returns {band: message} for those the emulator refused."""
    import pipeline
    unit = EMPTY_UNIT if case.no_texture else CASE_UNIT
    made = []
    if not case.no_texture:
        made.append(_make_texture(ctx, case))
        made[-1].use(unit)
    if case.sampler is not None:
        made.append(_make_sampler(ctx, case.sampler))
        made[-1].use(unit)
    units = {"tex": COORDS_UNIT, "itex": INT_UNIT, "utex": UINT_UNIT}
    units[("tex", "itex", "utex")[case.sampler_kind]] = unit
    refused = {}
    for band in case.bands:
        if (slot, band) in skip:
            continue
        if band == 0:
            corners = case.corners[[0, 1, 2, 0, 2, 3]]
            made.append(ctx.buffer(corners.tobytes()))
            made.append(ctx.vertex_array(programs.implicit, [(made[-1], "4f 2f", "in_pos", "in_uv")]))
            vao = made[-1]
        else:
            vao = programs.quads[band]
        program = vao.program
        for name, value in units.items():
            program[name].value = value
        program["coords"].value = COORDS_UNIT
        program["kind"].value = case.sampler_kind
        if band < 2:
            program["from_coords"].value = band == 1
        ctx.viewport = (0, slot * CASE_SIZE + band * BAND_ROWS, CASE_SIZE, BAND_ROWS)
        try:
            vao.render()
        except pipeline.Error as error:    # only the emulator refuses
            refused[band] = str(error)
    if case.sampler is not None:
        ctx.clear_samplers(unit, unit + 1)
    for thing in made:
        thing.release()
    return refused


def draw_batch(ctx, programs, cases, skip=frozenset()):
    """Draws `cases` (None: an empty slot) one above the other, without the (slot, band)s in `skip`. Returns
    (uint8 pixels (rows, CASE_SIZE, 4), bottom row first; {(slot, band): message} of the refused bands)."""
    height = CASE_SIZE * len(cases)
    colour = ctx.renderbuffer((CASE_SIZE, height))
    fbo = ctx.framebuffer(color_attachments=[colour])
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    where = np.zeros((height, LOOKUPS_PER_ROW, 4), np.float32)
    for slot, case in enumerate(cases):
        if case is not None:
            where[slot * CASE_SIZE:(slot + 1) * CASE_SIZE] = case.coordinates
    made = [ctx.texture((LOOKUPS_PER_ROW, height), 4, where.tobytes(), dtype="f4"),
            ctx.texture((1, 1), 4, dtype="i4"), ctx.texture((1, 1), 4, dtype="u4"), ctx.texture((1, 1), 4)]
    made[0].filter = (NEAREST, NEAREST)
    for unit, texture in zip((COORDS_UNIT, INT_UNIT, UINT_UNIT, EMPTY_UNIT), made):
        texture.use(unit)
    made.pop().release()                    # GL unbinds a deleted texture: the unit holds none
    ctx.clear_samplers(0, EMPTY_UNIT + 1)
    refused = {}
    for slot, case in enumerate(cases):
        if case is not None:
            refused.update({(slot, band): message
                            for band, message in _draw_case(ctx, programs, case, slot, skip).items()})
    pixels = np.frombuffer(fbo.read(components=4), np.uint8).reshape(height, CASE_SIZE, 4).copy()
    for thing in made + [fbo, colour]:
        thing.release()
    return pixels, refused


def bits_of(pixels):
    """Each pixel's four bytes as the 32 bits the shader packed into them."""
    p = pixels.astype(np.uint32)
    return (p[..., 0] << 24) | (p[..., 1] << 16) | (p[..., 2] << 8) | p[..., 3]


# --- comparing ---

@dataclass
class Difference:
    """Bits of one band of a case that differ from llvmpipe's (or compiled from debug mode's)."""
    case: Case
    slot: int
    band: int
    against: str               # "llvmpipe" or "debug mode"
    lookups: int               # lookups that differ
    of: int                    # lookups in the band
    example: str


def _lookup_ids(band):
    """Which lookup each pixel of a band shows: each pixel its own in the perspective band, 4 pixels per
    lookup in the others."""
    rows, columns = np.mgrid[0:BAND_ROWS, 0:CASE_SIZE]
    return rows * CASE_SIZE + columns if band == 0 else rows * LOOKUPS_PER_ROW + columns // 4


def _value(bits, case, is_size):
    if is_size or case.sampler_kind == 1:
        return str(int(np.uint32(bits).view(np.int32)))
    if case.sampler_kind == 2:
        return str(int(bits))
    return repr(float(np.uint32(bits).view(np.float32)))


def _example(case, band, row, column, expected, actual):
    """One differing lookup: where, what it looked up, the two results' bits."""
    channel = column % 4
    if band == 0:
        what = f"pixel ({column}, {row}) of the perspective quad"
    else:
        s, t, z, w = (float(v) for v in case.coordinates[band * BAND_ROWS + row, column // 4])
        if band == 1:
            what = f"texture(s={s!r}, t={t!r})"
        elif band == 2:
            what = f"textureLod(s={s!r}, t={t!r}, lod={z!r})"
        elif w > 0:
            group = case.coordinates[band * BAND_ROWS + row - row % 2, column // 4, 2]
            what = f"textureSize(lod={int(group)}) and (lod={int(group) + 1})"
        else:
            what = f"texelFetch(({int(s)}, {int(t)}), lod={int(z)})"
    is_size = band == 3 and case.coordinates[band * BAND_ROWS + row, column // 4, 3] > 0
    return (f"{what} channel {channel}: expected {expected:#010x} ({_value(expected, case, is_size)}), "
            f"got {actual:#010x} ({_value(actual, case, is_size)})")


def band_differences(case, slot, band, actual, expected, against):
    """A Difference if the band's bits (uint32 arrays of the band's rows) differ, else None."""
    differs = actual != expected
    if not differs.any():
        return None
    row, column = (int(v) for v in np.argwhere(differs)[0])
    differing_lookups = len(np.unique(_lookup_ids(band)[differs]))
    return Difference(case, slot, band, against, differing_lookups, LOOKUPS_PER_BAND[band],
                      _example(case, band, row, column, int(expected[row, column]), int(actual[row, column])))


class Pipelines:
    """The emulator (compiled and in debug mode) and llvmpipe, with the fuzzer's programs on each."""

    def __init__(self, folder):
        import pipeline

        from . import reference
        shaders = shader_module(folder)
        self.compiled = Programs(pipeline.create_context(), shaders)
        self.debug = Programs(pipeline.create_context(debug=True), shaders)
        self.opengl_ctx = reference.create_context()
        reference.reset_state(self.opengl_ctx)
        with self.opengl_ctx:
            self.opengl = Programs(self.opengl_ctx, shaders)

    def check(self, cases, debugged):
        """Draws a batch on the three; returns ([Difference], {(slot, band): refusal message})."""
        compiled, refused = draw_batch(self.compiled.ctx, self.compiled, cases)
        with self.opengl_ctx:
            opengl, _ = draw_batch(self.opengl_ctx, self.opengl, cases, skip=set(refused))
        debug_cases = [case if debugged(case) else None for case in cases]
        debug = None
        if any(debug_cases):
            debug, _ = draw_batch(self.debug.ctx, self.debug, debug_cases, skip=set(refused))
        compiled, opengl = bits_of(compiled), bits_of(opengl)
        debug = bits_of(debug) if debug is not None else None
        found = []
        for slot, case in enumerate(cases):
            for band in case.bands:
                if (slot, band) in refused:
                    continue
                rows = slice(slot * CASE_SIZE + band * BAND_ROWS, slot * CASE_SIZE + (band + 1) * BAND_ROWS)
                found.append(band_differences(case, slot, band, compiled[rows], opengl[rows], "llvmpipe"))
                if debug_cases[slot] is not None:
                    found.append(band_differences(case, slot, band, compiled[rows], debug[rows], "debug mode"))
        return [d for d in found if d is not None], refused


def reproducer_source(case, slot, bands):
    """A scene drawing the case's `bands` in the slot where it was found (the same pixels, so the same
    rasterisation), with the fuzzer's shaders as its own."""
    kept = replace(case, bands=tuple(bands))
    names = ", ".join(BANDS[b] for b in bands)
    header = (f'"""Texture fuzzer case {case.index} of seed {case.seed} (python -m pipeline fuzz-textures), the '
              f'bands {names}: {case.describe()}. `python -m pipeline compare THIS_FILE` draws it on both."""\n')
    body = SHADERS.split('"""', 2)[2]
    return (header + "import sys\n\nfrom pipeline.tools.texture_fuzz import Case, render_reproducer\n" + body +
            f"\n\nCASE = Case.from_json({kept.to_json()!r})\nSLOT = {slot}\n\n\n"
            "def render(ctx):\n"
            "    return render_reproducer(ctx, sys.modules[__name__], CASE, SLOT)\n")


def render_reproducer(ctx, shaders, case, slot):
    """A reproducer scene's pixels: the case alone, in its slot. A band the emulator refuses raises its
    pipeline.Error (drawn on llvmpipe only, it would show as a difference)."""
    import pipeline
    pixels, refused = draw_batch(ctx, Programs(ctx, shaders), [None] * slot + [case])
    if refused:
        raise pipeline.Error("; ".join(refused.values()))
    return pixels


def _per_band():
    return dict.fromkeys(range(len(BANDS)), 0)


@dataclass
class Campaign:
    cases: int = 0
    lookups: dict = field(default_factory=_per_band)      # band -> lookups compared with llvmpipe
    debugged: dict = field(default_factory=_per_band)     # band -> lookups compared with debug mode
    refused: dict = field(default_factory=_per_band)      # band -> bands the emulator refused
    refusals: dict = field(default_factory=dict)          # refusal message -> bands
    differences: list = field(default_factory=list)


def run_campaign(indices, seed, per_program, folder, debug_every=10, progress=True):
    """Draws and compares the cases `indices` of `seed`, --per-program at a time; returns the Campaign, with a
    reproducer in `folder` for each case that differs."""
    from tqdm import tqdm
    indices, folder = list(indices), Path(folder)
    pipelines = Pipelines(folder)
    result = Campaign()
    debugged = (lambda case: case.index % debug_every == 0) if debug_every else (lambda case: False)
    with tqdm(total=len(indices), desc="fuzz-textures", unit="case", disable=not progress) as bar:
        for start in range(0, len(indices), per_program):
            batch = [random_case(seed, index) for index in indices[start:start + per_program]]
            found, refused = pipelines.check(batch, debugged)
            for slot, case in enumerate(batch):
                for band in case.bands:
                    if (slot, band) in refused:
                        result.refused[band] += 1
                        message = refused[slot, band]
                        result.refusals[message] = result.refusals.get(message, 0) + 1
                        continue
                    result.lookups[band] += LOOKUPS_PER_BAND[band]
                    result.debugged[band] += LOOKUPS_PER_BAND[band] if debugged(case) else 0
            result.differences += found
            for slot in sorted({d.slot for d in found}):
                case = batch[slot]
                bands = sorted({d.band for d in found if d.slot == slot})
                path = folder / f"texture_case_{seed}_{case.index}.py"
                path.write_text(reproducer_source(case, slot, bands))
            result.cases += len(batch)
            bar.update(len(batch))
    return result


def report(result, seed, folder):
    """Each differing case, then the campaign's table."""
    lines = []
    for index in sorted({d.case.index for d in result.differences}):
        differences = [d for d in result.differences if d.case.index == index]
        lines.append(f"case {index} (seed {seed}, slot {differences[0].slot}): {differences[0].case.describe()}")
        for d in differences:
            lines.append(f"  {BANDS[d.band]}: {d.lookups} of {d.of} lookups differ from {d.against}; {d.example}")
        lines.append(f"  reproducer: {Path(folder) / f'texture_case_{seed}_{index}.py'}\n")
    for message, count in sorted(result.refusals.items(), key=lambda item: -item[1]):
        lines.append(f"refused {count} band(s): {message}")
    lines.append(f"{'band':12} {'lookups':>8} {'debugged':>8} {'refused':>8} {'differ':>7} {'vs debug':>8}")
    for band, name in enumerate(BANDS):
        differ = sum(d.lookups for d in result.differences if d.band == band and d.against == "llvmpipe")
        debug = sum(d.lookups for d in result.differences if d.band == band and d.against == "debug mode")
        lines.append(f"{name:12} {result.lookups[band]:8} {result.debugged[band]:8} {result.refused[band]:8} "
                     f"{differ:7} {debug:8}")
    lines.append(f"{result.cases} cases (seed {seed}): {len({d.case.index for d in result.differences})} differ")
    return "\n".join(lines)


def configure_parser(p):
    p.add_argument("--cases", type=int, default=1000, help="random cases (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument("--per-program", type=int, default=16, help="cases drawn into one framebuffer (default 16)")
    p.add_argument("--debug-every", type=int, default=10,
                   help="draw every N-th case in debug mode too (default 10; 0: never)")
    p.add_argument("--out", default="fuzz_textures_output", help="where the shaders and reproducers go")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args):
    try:
        result = run_campaign(range(args.cases), args.seed, args.per_program, args.out, args.debug_every,
                              not args.no_progress)
    except Exception:
        traceback.print_exc()
        return 2
    print(report(result, args.seed, args.out))
    return 1 if result.differences else 0
