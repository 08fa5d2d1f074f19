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

--targets adds the other targets, each case drawing four bands of lookups chosen from its target's row of
LOOKUPS (one generated fragment shader per target and program group, a `branch` uniform picking the lookup and
its constant texel offset among OFFSETS):

  cube     samplerCube on f1/f2/f4 cubes, faces 1 to 33 texels square, random faces, build_mipmaps sometimes,
           every (min, mag) pair; directions at random, on face edges and corners, on axis ties, specials
  array    sampler2DArray, 1 to 6 layers, layers from r (the .5 ties, specials), texelFetch in and out of range,
           wraps and sampler objects (border colours, lods)
  3D       sampler3D, sides 1 to 17 (depth 1 and non-powers of two), repeat_x/y/z, sampler objects, mipmaps
  shadow   depth textures (Z24) through sampler2DShadow with every compare_func, NEAREST/LINEAR, both wraps,
           references on the stored values, their float neighbours, NaN, infinities and outside [0, 1]; with
           compare_func '' through sampler2D
  offsets  the *Offset forms on the 2D cases' float textures and states

Offsets are -32 and 31 (GL's limits), beyond them (Mesa does not check) and small. The lookups read their
coordinates from an 'f4' texture, 4 pixels (one per channel) per lookup and row; the rows of a band go in 4x2
pixel pairs (the same coordinates twice) for cubes, textureSize and the lookups whose coordinates move over the
pair to make a level of detail, and half the time for the others. llvmpipe decides some things for a 4x2 vector
of pixels at once, the emulator per pixel: cube lookups whose direction moves within a pair keep one minor axis
exactly 0 (no lane can then fall off a face in both axes on a level of 2x2 texels or more) and, on mipmapped
LINEAR cubes, a small enough level of detail never to mix the 1x1 level (every lane a corner) with others in one
vector; a difference that is only -0.0 or a denormal against llvmpipe's +0.0 is reported as the known mip lerp
of the vector (llvmpipe lerps all 8 pixels when one needs it).

Cases are seeded by (seed, index): case i of seed S is the same whatever --cases and --per-program are,
though its place in the framebuffer (so its rasterisation) follows --per-program. The target is drawn from
its own generator, seeded (seed, index, 1), among --targets; a 2D case's generator is seeded (seed, index) as
before the other targets existed, so case i of a 2D campaign (--targets 2D, the library's default) is the
same case as before, and case i of any campaign, when it is 2D, too. The other targets' cases draw from
(seed, index, 2).
Exit codes: 0 no difference, 1 differences, 2 error.
"""
from __future__ import annotations

import base64
import json
import re
import traceback
from collections import defaultdict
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

_SHADERS_2D = '''"""The texture fuzzer's shaders (pipeline/tools/texture_fuzz.py). Each pixel shows the 32 bits of
channel x % 4 of one lookup; `kind` picks the 2D sampler uniform read (0 sampler2D, 1 isampler2D, 2 usampler2D);
the other targets' `branch` their lookup."""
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


TARGETS = ("2D", "cube", "array", "3D", "shadow", "offsets")
TARGET_STREAM, TARGET_CASE_STREAM = 1, 2       # the third number seeding a case's target, and its lookups
# the other targets' lookups, by the sampler they read (a shadow case with compare_func '' reads its depths
# through 'depth', a sampler2D): (name, the lookup in the dialect, what p.w holds). In the lookup, `p` is the
# lookup's coordinates (xyz: the target's coordinates, or texels for texelFetch; w: a lod, q or level), `m` the
# same moving over the 4x2 pixel pair (by e.x a pixel, its components that are 0 staying 0), `e` a second
# vec4 (gradients, bias, a scale), OFFSET a constant offset of OFFSETS.
SIZE2 = "vec4(vec2(textureSize(tex, int(p.w))), vec2(textureSize(tex, int(p.w) + 1)))"
SIZE3 = "vec4(vec3(textureSize(tex, int(p.w))), float(textureSize(tex, int(p.w) + 1).x))"
LOOKUPS = {
    "cube": (("textureLod", "textureLod(tex, p.xyz, p.w)", "lod"), ("texture", "texture(tex, m.xyz)", ""),
             ("texture bias", "texture(tex, m.xyz, e.w)", ""),
             ("textureGrad", "textureGrad(tex, p.xyz, e.xyz, e.w * e.zxy)", ""), ("textureSize", SIZE2, "level")),
    "array": (("textureLod", "textureLod(tex, p.xyz, p.w)", "lod"), ("texture", "texture(tex, m.xyz)", ""),
              ("texture bias", "texture(tex, m.xyz, e.w)", ""),
              ("textureGrad", "textureGrad(tex, p.xyz, e.xy, e.w * e.yz)", ""),
              ("texelFetch", "texelFetch(tex, ivec3(p.xyz), int(p.w))", "level"), ("textureSize", SIZE3, "level"),
              ("textureOffset", "textureOffset(tex, m.xyz, OFFSET)", ""),
              ("textureOffset bias", "textureOffset(tex, m.xyz, OFFSET, e.w)", ""),
              ("textureLodOffset", "textureLodOffset(tex, p.xyz, p.w, OFFSET)", "lod"),
              ("textureGradOffset", "textureGradOffset(tex, p.xyz, e.xy, e.w * e.yz, OFFSET)", ""),
              ("texelFetchOffset", "texelFetchOffset(tex, ivec3(p.xyz), int(p.w), OFFSET)", "level")),
    "volume": (("textureLod", "textureLod(tex, p.xyz, p.w)", "lod"), ("texture", "texture(tex, m.xyz)", ""),
               ("texture bias", "texture(tex, m.xyz, e.w)", ""),
               ("textureGrad", "textureGrad(tex, p.xyz, e.xyz, e.w * e.zxy)", ""),
               ("texelFetch", "texelFetch(tex, ivec3(p.xyz), int(p.w))", "level"), ("textureSize", SIZE3, "level"),
               ("textureProj", "textureProj(tex, m)", "q"), ("textureProjLod", "textureProjLod(tex, p, e.w)", "q"),
               ("textureProjGrad", "textureProjGrad(tex, p, e.xyz, e.w * e.zxy)", "q"),
               ("textureOffset", "textureOffset(tex, m.xyz, OFFSET)", ""),
               ("textureLodOffset", "textureLodOffset(tex, p.xyz, p.w, OFFSET)", "lod"),
               ("textureGradOffset", "textureGradOffset(tex, p.xyz, e.xyz, e.w * e.zxy, OFFSET)", ""),
               ("textureProjOffset", "textureProjOffset(tex, m, OFFSET, e.w)", "q"),
               ("texelFetchOffset", "texelFetchOffset(tex, ivec3(p.xyz), int(p.w), OFFSET)", "level")),
    "shadow": (("texture", "vec4(texture(tex, m.xyz))", ""), ("texture bias", "vec4(texture(tex, m.xyz, e.w))", ""),
               ("textureProj", "vec4(textureProj(tex, m))", "q"),
               ("textureLod", "vec4(textureLod(tex, p.xyz, p.w))", "lod"),
               ("textureGrad", "vec4(textureGrad(tex, p.xyz, e.xy, e.w * e.yx))", ""),
               ("textureProjLod", "vec4(textureProjLod(tex, p, e.w))", "q"),
               ("textureProjGrad", "vec4(textureProjGrad(tex, p, e.xy, e.w * e.yx))", "q"),
               ("textureOffset", "vec4(textureOffset(tex, m.xyz, OFFSET))", ""),
               ("textureLodOffset", "vec4(textureLodOffset(tex, p.xyz, p.w, OFFSET))", "lod"),
               ("textureGradOffset", "vec4(textureGradOffset(tex, p.xyz, e.xy, e.w * e.yx, OFFSET))", ""),
               ("textureProjOffset", "vec4(textureProjOffset(tex, m, OFFSET))", "q"), ("textureSize", SIZE2, "level")),
    "depth": (("texture", "texture(tex, m.xy)", ""), ("textureLod", "textureLod(tex, p.xy, p.w)", "lod"),
              ("textureGrad", "textureGrad(tex, p.xy, e.xy, e.w * e.yx)", ""),
              ("textureProj", "textureProj(tex, m.xyw)", "q"),
              ("texelFetch", "texelFetch(tex, ivec2(p.xy), int(p.w))", "level"),
              ("textureOffset", "textureOffset(tex, m.xy, OFFSET)", ""),
              ("texelFetchOffset", "texelFetchOffset(tex, ivec2(p.xy), int(p.w), OFFSET)", "level")),
    "offsets": (("textureOffset", "textureOffset(tex, m.xy, OFFSET)", ""),
                ("textureOffset bias", "textureOffset(tex, m.xy, OFFSET, e.w)", ""),
                ("textureLodOffset", "textureLodOffset(tex, p.xy, p.w, OFFSET)", "lod"),
                ("textureGradOffset", "textureGradOffset(tex, p.xy, e.xy, e.w * e.yx, OFFSET)", ""),
                ("textureProjOffset", "textureProjOffset(tex, m.xyw, OFFSET)", "q"),
                ("textureProjOffset vec4", "textureProjOffset(tex, m, OFFSET, e.w)", "q"),
                ("textureProjLodOffset", "textureProjLodOffset(tex, p, e.w, OFFSET)", "q"),
                ("textureProjGradOffset", "textureProjGradOffset(tex, p.xyw, e.xy, e.w * e.yx, OFFSET)", "q"),
                ("texelFetchOffset", "texelFetchOffset(tex, ivec2(p.xy), int(p.w), OFFSET)", "level")),
}
SAMPLER_TYPES = {"cube": "samplerCube", "array": "sampler2DArray", "volume": "sampler3D",
                 "shadow": "sampler2DShadow", "depth": "sampler2D", "offsets": "sampler2D"}
# how m moves over the 4x2 pair, per pixel (fx in 0..3, fy in 0..1): never the shadow reference or the layer,
# nor q. The components that do not move are copied, not added a constant 0.0: NIR folds `x + 0.0 * y` to x,
# which the emulator does not (a -0.0 q turned into +0.0 on one of them only)
MOVES = {"cube": "vec3(fx, fy, fx - fy)", "volume": "vec3(fx, fy, fy - fx)"}
OFFSETS = {2: ("ivec2(-32, 31)", "ivec2(31, -32)", "ivec2(1, -2)", "ivec2(-100, 1000)"),
           3: ("ivec3(-32, 31, -32)", "ivec3(31, -32, 31)", "ivec3(2, -1, 0)", "ivec3(1000, -100, 77)")}
OFFSET_SIZE = {"volume": 3}
EXPLICIT_LOD = ("textureLod", "textureLodOffset", "textureProjLod", "textureProjLodOffset")
IMPLICIT_LOD = ("texture", "textureProj", "textureOffset", "textureProjOffset")
GROUPS = ("implicit", "explicit", "other")   # programs apart: the emulator refuses a state for a whole program


def _function(expression):
    return expression.removeprefix("vec4(").split("(")[0]


def lookup_group(expression):
    function = _function(expression)
    return "explicit" if function in EXPLICIT_LOD else "implicit" if function in IMPLICIT_LOD else "other"


def branches(sampler, group):
    """The group's (name, offset index or None, GLSL-dialect lookup) in the order of its `branch` uniform."""
    found = []
    for name, expression, _ in LOOKUPS[sampler]:
        if lookup_group(expression) == group:
            offsets = OFFSETS[OFFSET_SIZE.get(sampler, 2)]
            found += ([(name, k, expression.replace("OFFSET", o)) for k, o in enumerate(offsets)]
                      if "OFFSET" in expression else [(name, None, expression)])
    return found


def _lookup_shader(sampler, group):
    lines = [f"\n\ndef {sampler}_{group}_fragment(gl_FragCoord: vec4, *, tex: {SAMPLER_TYPES[sampler]}, "
             "coords: sampler2D, branch: int) -> vec4:",
             "    pixel = ivec2(gl_FragCoord.xy)",
             "    p = texelFetch(coords, ivec2(pixel.x // 4, pixel.y), 0)",
             f"    e = texelFetch(coords, ivec2(pixel.x // 4 + {LOOKUPS_PER_ROW}, pixel.y), 0)",
             "    fx = float(pixel.x % 4)", "    fy = float(pixel.y % 2)",
             f"    m = vec4(p.xyz + e.x * {MOVES[sampler]} * vec3(notEqual(p.xyz, vec3(0.0))), p.w)" if sampler in MOVES
             else "    m = vec4(p.xy + e.x * vec2(fx, fy) * vec2(notEqual(p.xy, vec2(0.0))), p.zw)",
             "    c = vec4(0.0)"]
    for k, (_, _, expression) in enumerate(branches(sampler, group)):
        lines += [f"    {'if' if k == 0 else 'elif'} branch == {k}:", f"        c = {expression}"]
    return "\n".join(lines + ["    return pack(floatBitsToUint(c[pixel.x % 4]))\n"])


SHADERS = _SHADERS_2D + "".join(_lookup_shader(sampler, group) for sampler in LOOKUPS for group in GROUPS
                                if branches(sampler, group))


@dataclass(frozen=True)
class Case:
    """One texture, its state and its lookups. levels: level 0's texels, then those written over levels 1, 2...
    after build_mipmaps; mipmaps: None or build_mipmaps' (base, max_level); sampler: None or a dict of filter,
    repeat, border (None or the colour) and lods (None or (min_lod, max_lod)); corners: the perspective quad's
    four vertices (x, y, z, w, u, v); coordinates: (CASE_SIZE rows, LOOKUPS_PER_ROW, 4) float32 read by the
    coordinate-driven bands (the other targets: twice as many columns, p then e); bands: the BANDS indexes
    drawn (the other targets: indexes into `lookups`, the bands' (lookup name, offset index or None)). size and
    repeat have three numbers in 3D, a cube's faces are level 0 one after the other, as moderngl takes them;
    compare: a depth texture's compare_func."""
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
    target: str = "2D"
    compare: str = ""
    lookups: tuple = ()

    @property
    def sampler_kind(self):
        return SAMPLER_KINDS[self.dtype[0]]

    @property
    def reads(self):
        """The LOOKUPS row its bands read (None for 2D)."""
        if self.target == "shadow":
            return "shadow" if self.compare else "depth"
        return {"2D": None, "3D": "volume"}.get(self.target, self.target)

    def band_name(self, band, offset=True):
        if self.target == "2D":
            return BANDS[band]
        name, offset = self.lookups[band] if offset else (self.lookups[band][0], None)
        return name if offset is None else f"{name} {OFFSETS[OFFSET_SIZE.get(self.reads, 2)][offset]}"

    def describe(self):
        """The texture and its state, in words."""
        def filters(pair):
            return f"({FILTER_NAMES[pair[0]]}, {FILTER_NAMES[pair[1]]})"
        if self.no_texture:
            text = f"no texture on the unit ({('sampler2D', 'isampler2D', 'usampler2D')[self.sampler_kind]})"
        else:
            text = f"{self.dtype} {'x'.join(map(str, self.size))} with {self.components} components"
            if self.target == "shadow":
                text = f"depth texture {self.size[0]}x{self.size[1]}, compare_func {self.compare!r}"
            elif self.target != "2D":
                text = f"{self.target} {text}"
            if self.mipmaps is not None:
                written = f", levels 1-{len(self.levels) - 1} written" if len(self.levels) > 1 else ""
                text += f", build_mipmaps{tuple(self.mipmaps)}{written}"
            text += f", filter {filters(self.filter)}, repeat {tuple(self.repeat)}"
            text += f", swizzle {self.swizzle!r}" if self.target != "shadow" else ""
        if self.target != "2D":
            text += "; lookups " + ", ".join(self.band_name(b) for b in self.bands)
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
            CASE_SIZE, -1, 4)
        fields["lookups"] = tuple(tuple(lookup) for lookup in fields.get("lookups", ()))
        for name in ("size", "mipmaps", "filter", "repeat", "bands"):
            fields[name] = None if fields[name] is None else tuple(fields[name])
        if fields["sampler"] is not None:
            fields["sampler"] = {k: None if v is None else tuple(v) for k, v in fields["sampler"].items()}
        return Case(**fields)


# --- random cases ---

def level_count(size):
    return max(size).bit_length()


def _side(rng, largest=70):
    return int(2 ** rng.integers(0, largest.bit_length())) if rng.random() < 0.4 else \
        int(rng.integers(1, largest + 1))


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


def _state_2d(rng, dtypes):
    """A 2D case's texture and state (the fields of Case from dtype to no_texture)."""
    dtype = str(rng.choice(dtypes))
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
    sampler = _random_sampler(rng, dtype, mipmaps is not None, no_texture, 2) if rng.random() < 0.35 else None
    repeat = (bool(rng.random() < 0.5), bool(rng.random() < 0.5))
    return dict(dtype=dtype, components=components, size=size, levels=levels, mipmaps=mipmaps, filter=filter_,
                repeat=repeat, swizzle=swizzle, sampler=sampler, no_texture=no_texture)


def _random_sampler(rng, dtype, mipmapped, no_texture, axes):
    border = tuple(float(v) for v in rng.choice(BORDER_VALUES, 4)) if rng.random() < 0.5 else None
    sampler_filter = random_filter(rng, dtype, mipmapped)
    if dtype[0] != "f" and border is not None:
        if no_texture:
            border = None
        else:           # an incomplete integer texture with a border goes through Mesa's float path:
            sampler_filter = (NEAREST, NEAREST)    # not emulated (pipeline.Error), so keep it complete
    lods = tuple(sorted(float(v) for v in rng.choice(LOD_LIMITS, 2))) if rng.random() < 0.6 else None
    return {"filter": sampler_filter, "repeat": tuple(bool(rng.random() < 0.5) for _ in range(axes)),
            "border": border, "lods": lods}


def random_case(seed, index, targets=("2D",)):
    """Case `index` of `seed`: the same whatever the campaign's size; its target one of `targets`, drawn from
    its own generator (so a 2D case is the same whatever `targets` holds)."""
    target = str(np.random.default_rng([seed, index, TARGET_STREAM]).choice(list(targets)))
    if target != "2D":
        return _target_case(seed, index, target)
    rng = np.random.default_rng([seed, index])
    state = _state_2d(rng, DTYPES)
    return Case(seed, index, **state, corners=_perspective_corners(rng),
                coordinates=_coordinates(rng, state["size"], level_count(state["size"])))


COMPARE_FUNCS = ("<=", "<", ">=", ">", "==", "!=", "0", "1", "")
SPECIAL_QS = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 1e-40, 1e30, -1.0], np.float32)
SPECIAL_REFERENCES = np.array([np.nan, np.inf, -np.inf, -0.0, 0.0, 1.0, 1e-40, -0.5, 1.5, 1e30], np.float32)
SPECIAL_DIRECTIONS = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e30, -1e-40], np.float32)


def _depths(rng, count):
    """Depths in [0, 1], on and beside k / 16777215, and outside [0, 1] (clamped on upload), NaN (0)."""
    values = rng.random(count).astype(np.float32)
    on_steps = rng.random(count) < 0.3
    steps = rng.integers(0, 1 << 24, count) / np.float64(16777215.0)
    values[on_steps] = (steps[on_steps] + rng.choice([-1e-9, 0, 1e-9], int(on_steps.sum()))).astype(np.float32)
    special = rng.random(count) < 0.05
    values[special] = rng.choice(np.array([np.nan, np.inf, -1.0, 2.0, -0.0], np.float32), int(special.sum()))
    return values


def stored_depths(case):
    """The depths as a shader reads them: Z24 (a float32 multiply, truncated), times float32(1 / 16777215)."""
    depths = np.frombuffer(case.levels[0], np.float32)
    z24 = (np.clip(np.nan_to_num(depths, nan=0.0), 0, 1).astype(np.float32) * np.float32(16777215.0))
    return z24.astype(np.uint32).astype(np.float32) * np.float32(1 / 16777215.0)


def _target_state(rng, target):
    """A cube, array, 3D or depth texture and its state (Case's fields from dtype to no_texture, compare)."""
    if target == "shadow":
        size = (_side(rng, 33), _side(rng, 33))
        image = int(rng.choice(IMAGE_FILTERS))
        filter_ = (image, image if rng.random() < 0.85 else NEAREST + LINEAR - image)
        return dict(dtype="f4", components=1, size=size, levels=(_depths(rng, size[0] * size[1]).tobytes(),),
                    mipmaps=None, filter=filter_, repeat=(bool(rng.random() < 0.5), bool(rng.random() < 0.5)),
                    swizzle="RGBA", sampler=None, no_texture=False, compare=str(rng.choice(COMPARE_FUNCS)))
    dtype, components = str(rng.choice(FLOAT_DTYPES)), int(rng.integers(1, 5))
    if target == "cube":
        side = _side(rng, 33)
        size, count = (side, side), 6 * side
    elif target == "array":
        size = (_side(rng, 33), _side(rng, 33), int(rng.integers(1, 7)))
        count = size[1] * size[2]
    else:
        size = (_side(rng, 17), _side(rng, 17), _side(rng, 17))
        count = size[1] * size[2]
    mipmaps = (0, 1000) if rng.random() < 0.5 else None
    axes = {"cube": 0, "array": 2, "3D": 3}[target]
    return dict(dtype=dtype, components=components, size=size, levels=(level_texels(rng, (size[0], count),
                components, dtype),), mipmaps=mipmaps, filter=random_filter(rng, dtype, mipmaps is not None),
                repeat=tuple(bool(rng.random() < 0.5) for _ in range(axes)),
                swizzle="RGBA" if rng.random() < 0.5 else "".join(rng.choice(list("RGBA01"), 4)),
                sampler=_random_sampler(rng, dtype, mipmaps is not None, False, axes)
                if axes and rng.random() < 0.35 else None, no_texture=False, compare="")


def _target_case(seed, index, target):
    rng = np.random.default_rng([seed, index, TARGET_CASE_STREAM])
    state = dict(_state_2d(rng, FLOAT_DTYPES), compare="") if target == "offsets" else _target_state(rng, target)
    case = Case(seed, index, **state, corners=np.zeros((4, 6), np.float32),
                coordinates=np.zeros((CASE_SIZE, 2 * LOOKUPS_PER_ROW, 4), np.float32), target=target)
    names = [name for name, _, _ in LOOKUPS[case.reads]]
    lookups = []
    for _ in BANDS:
        name = names[rng.integers(len(names))]
        lookups.append((name, int(rng.integers(4)) if "OFFSET" in _table(case.reads)[name][0] else None))
    case = replace(case, lookups=tuple(lookups))
    return replace(case, coordinates=_target_coordinates(rng, case))


def _table(reads):
    return {name: (expression, w) for name, expression, w in LOOKUPS[reads]}


def _has_linear(case):
    filters = case.sampler["filter"] if case.sampler is not None else case.filter
    return LINEAR in (IMAGE_FILTER_OF[filters[0]], filters[1])


def _directions(rng, count, side, linear, corner_free):
    """Cube directions: at random, near the faces' edges and corners (texel centres and edges), on axis ties,
    specials; never a NaN t with LINEAR (llvmpipe reads outside the face then). corner_free: a major axis of
    +-1 and one minor axis exactly 0, no specials (no lane falls off a face in both axes)."""
    rows = np.arange(count)
    axis, sign = rng.integers(0, 3, count), rng.choice([-1.0, 1.0], count)
    d = rng.uniform(-1, 1, (count, 3))
    if corner_free:
        d[rows, axis] = sign
        d[rows, (axis + rng.integers(1, 3, count)) % 3] = 0.0
        return d.astype(np.float32)
    kind = rng.integers(0, 5, count)
    edge = rng.choice([-1.0, 1.0], (count, 3)) * (1 - rng.integers(0, 3, (count, 3)) / (2.0 * side))
    edge[rows, axis] = sign
    d = np.where((kind == 1)[:, None], edge, d)
    tie = d.copy()
    tie[rows, (axis + 1) % 3] = np.abs(tie[rows, axis]) * np.sign(tie[rows, (axis + 1) % 3])
    d = np.where((kind == 2)[:, None], tie, d).astype(np.float32)
    special = (kind == 3)[:, None] & (rng.random((count, 3)) < 0.4)
    d[special] = rng.choice(SPECIAL_DIRECTIONS, int(special.sum()))
    if linear:
        d[np.isnan(d[:, 1]), 1] = 0.25
    return d


def _references(rng, count, case):
    """The stored depths, their float neighbours, specials, and at random in [-0.2, 1.2]."""
    stored = rng.choice(stored_depths(case), count)
    choices = [stored, np.nextafter(stored, np.float32(-np.inf)), np.nextafter(stored, np.float32(np.inf)),
               rng.uniform(-0.2, 1.2, count).astype(np.float32), rng.choice(SPECIAL_REFERENCES, count)]
    return np.choose(rng.choice(5, count, p=[0.3, 0.2, 0.2, 0.2, 0.1]), choices).astype(np.float32)


def _points(rng, count, case, moving):
    """A lookup's coordinates (s, t, r) for the case's target."""
    size = case.size
    if case.target == "cube":
        linear = _has_linear(case)
        return _directions(rng, count, size[0], linear, moving and linear)
    s, t = _axis_coordinates(rng, count, size[0]), _axis_coordinates(rng, count, size[1])
    if case.target == "3D":
        r = _axis_coordinates(rng, count, size[2])
    elif case.target == "array":
        r = np.where(rng.random(count) < 0.5, rng.integers(-1, size[2] + 1, count) +
                     rng.choice([0.0, 0.5, -0.5, 1.5], count), rng.uniform(-1, size[2] + 1, count))
        special = rng.random(count) < 0.1
        r[special] = rng.choice(SPECIAL_COORDINATES, int(special.sum()))
    elif case.target == "shadow":
        r = _references(rng, count, case)
    else:
        r = rng.uniform(-1, 2, count)
    return np.stack([s, t, r], axis=1).astype(np.float32)


def _target_coordinates(rng, case):
    """The bands' p and e (see LOOKUPS), in 4x2 pairs where one lookup's 8 pixels must agree."""
    rows = np.zeros((CASE_SIZE, 2 * LOOKUPS_PER_ROW, 4), np.float32)
    count = BAND_ROWS * LOOKUPS_PER_ROW
    extent = case.size[:3] if case.target == "3D" else case.size[:2]
    levels = level_count(extent)
    for band, (name, _) in enumerate(case.lookups):
        expression, w = _table(case.reads)[name]
        moving = re.search(r"\bm\b", expression) is not None
        p = np.zeros((count, 4), np.float32)
        if name.startswith("texel"):
            sides = extent + (case.size[2],) if case.target == "array" else extent
            for k, side in enumerate(sides):
                p[:, k] = rng.integers(-3, side + 3, count)
                special = rng.random(count) < 0.05
                p[special, k] = rng.choice(SPECIAL_TEXELS, int(special.sum()))
        else:
            p[:, :3] = _points(rng, count, case, moving)
        if w == "q":
            p[:, 3] = rng.choice([-1.0, 1.0], count) * 2.0 ** rng.uniform(-2, 2, count)
            special = rng.random(count) < 0.1
            p[special, 3] = rng.choice(SPECIAL_QS, int(special.sum()))
        elif w == "level":
            p[:, 3] = rng.integers(-2, levels + 2, count)
        else:
            p[:, 3] = _lods(rng, count, levels)
        e = np.zeros((count, 4), np.float32)
        e[:, :3] = rng.choice([-1.0, 1.0], (count, 3)) * 2.0 ** rng.uniform(-12, 1, (count, 3))
        e[:, 3] = _lods(rng, count, levels)
        if moving and case.target == "cube" and _has_linear(case) and case.mipmaps is not None and levels > 1:
            # every lane of a vector on levels of 2x2 or more: rho (about 6 N step at most) below 2^(levels-2.5)
            e[:, 0] *= 2.0 ** (levels - 2.5) / (6 * case.size[0]) / np.abs(e[:, 0]) * 2.0 ** rng.uniform(-8, 0, count)
            e[:, 3] = -rng.uniform(0, 4, count)
        block = np.concatenate([p.reshape(BAND_ROWS, -1, 4), e.reshape(BAND_ROWS, -1, 4)], axis=1)
        if case.target == "cube" or moving or name == "textureSize" or rng.random() < 0.5:
            block[1::2] = block[0::2]
        rows[band * BAND_ROWS:(band + 1) * BAND_ROWS] = block
    return rows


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
    texture() on the float path, when the min and mag image filters differ) and their full-screen quads; the
    other targets' programs (one per LOOKUPS row and GROUPS entry) are compiled when first drawn."""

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
        self.shaders, self.quad, self.lookup_quads = shaders, quad, {}

    def lookup(self, case, band):
        """The vertex array drawing one of the other targets' bands, and the value of its `branch`."""
        name, offset = case.lookups[band]
        group = lookup_group(_table(case.reads)[name][0])
        key = (case.reads, group)
        if key not in self.lookup_quads:
            from .scene import program_pair
            program = program_pair(self.ctx, python=(self.shaders.plain_vertex,
                                                     getattr(self.shaders, f"{case.reads}_{group}_fragment")))
            self.lookup_quads[key] = self.ctx.vertex_array(program, [(self.quad, "4f 8x", "in_pos")])
        return self.lookup_quads[key], [(n, o) for n, o, _ in branches(*key)].index((name, offset))


def _make_texture(ctx, case):
    if case.target == "shadow":
        texture = ctx.depth_texture(case.size, case.levels[0])
        texture.compare_func = case.compare
    elif case.target in ("cube", "array", "3D"):
        make = {"cube": ctx.texture_cube, "array": ctx.texture_array, "3D": ctx.texture3d}[case.target]
        texture = make(case.size, case.components, case.levels[0], dtype=case.dtype)
    else:
        texture = ctx.texture(case.size, case.components, case.levels[0], dtype=case.dtype)
    if case.mipmaps is not None:
        texture.build_mipmaps()             # every level, then the base and max level asked for
        if tuple(case.mipmaps) != (0, 1000):
            texture.build_mipmaps(*case.mipmaps)
        for level, texels in enumerate(case.levels[1:], start=1):
            texture.write(texels, level=level)
    texture.filter = tuple(case.filter)
    for axis, repeat in zip("xyz", case.repeat):
        setattr(texture, f"repeat_{axis}", repeat)
    if case.target != "shadow":
        texture.swizzle = case.swizzle
    return texture


def _make_sampler(ctx, settings):
    lods = settings["lods"] or (-1000.0, 1000.0)
    repeat = dict(zip(("repeat_x", "repeat_y", "repeat_z"), settings["repeat"]))
    return ctx.sampler(filter=tuple(settings["filter"]), **repeat, border_color=settings["border"],
                       min_lod=lods[0], max_lod=lods[1])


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
        if case.target != "2D":
            vao, branch = programs.lookup(case, band)
            vao.program["tex"].value, vao.program["coords"].value = unit, COORDS_UNIT
            vao.program["branch"].value = branch
        elif band == 0:
            corners = case.corners[[0, 1, 2, 0, 2, 3]]
            made.append(ctx.buffer(corners.tobytes()))
            made.append(ctx.vertex_array(programs.implicit, [(made[-1], "4f 2f", "in_pos", "in_uv")]))
            vao = made[-1]
        else:
            vao = programs.quads[band]
        if case.target == "2D":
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
    where = np.zeros((height, 2 * LOOKUPS_PER_ROW, 4), np.float32)
    for slot, case in enumerate(cases):
        if case is not None:
            where[slot * CASE_SIZE:(slot + 1) * CASE_SIZE, :case.coordinates.shape[1]] = case.coordinates
    made = [ctx.texture((2 * LOOKUPS_PER_ROW, height), 4, where.tobytes(), dtype="f4"),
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
    known: str = ""            # a known cause, when the bits show it

    @property
    def key(self):
        return self.case.target, self.case.band_name(self.band, offset=False)


MIP_LERP = "known: mip lerp of the 4x2 vector (llvmpipe's +0.0 for a -0.0 or denormal)"
GRAD_FILTER = ("known: min or mag filter chosen for the 4x2 vector (textureGrad* with different min and mag "
               "filters, which the emulator does not refuse)")


def _known_cause(case, band, against, actual, expected):
    """A cause the differing bits (or the band) show: the 4x2 vector's mip lerp, or its choice of filter."""
    if against != "llvmpipe":
        return ""
    tiny = np.abs(actual.view(np.float32)) < np.finfo(np.float32).tiny      # +-0 and denormals
    if case.sampler_kind == 0 and np.all(expected == 0) and np.all(tiny):
        return MIP_LERP
    filters = case.sampler["filter"] if case.sampler is not None else case.filter
    rows = case.coordinates[band * BAND_ROWS:(band + 1) * BAND_ROWS]
    if (case.target != "2D" and "Grad" in case.lookups[band][0] and IMAGE_FILTER_OF[filters[0]] != filters[1]
            and not np.array_equal(rows[0::2], rows[1::2], equal_nan=True)):
        return GRAD_FILTER
    return ""


def lookups_in(case, band):
    return LOOKUPS_PER_BAND[band] if case.target == "2D" else LOOKUPS_PER_ROW * BAND_ROWS


def _lookup_ids(case, band):
    """Which lookup each pixel of a band shows: each pixel its own in the perspective band, 4 pixels per
    lookup in the others."""
    rows, columns = np.mgrid[0:BAND_ROWS, 0:CASE_SIZE]
    return rows * CASE_SIZE + columns if band == 0 and case.target == "2D" else rows * LOOKUPS_PER_ROW + columns // 4


def _value(bits, case, is_size):
    if is_size or case.sampler_kind == 1:
        return str(int(np.uint32(bits).view(np.int32)))
    if case.sampler_kind == 2:
        return str(int(bits))
    return repr(float(np.uint32(bits).view(np.float32)))


def _example(case, band, row, column, expected, actual):
    """One differing lookup: where, what it looked up, the two results' bits."""
    channel = column % 4
    if case.target != "2D":
        p, e = (tuple(float(v) for v in case.coordinates[band * BAND_ROWS + row, column // 4 + k * LOOKUPS_PER_ROW])
                for k in (0, 1))
        what = f"{case.band_name(band)} at p={p}, e={e}"
    elif band == 0:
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
    is_size = case.target == "2D" and band == 3 and case.coordinates[band * BAND_ROWS + row, column // 4, 3] > 0
    return (f"{what} channel {channel}: expected {expected:#010x} ({_value(expected, case, is_size)}), "
            f"got {actual:#010x} ({_value(actual, case, is_size)})")


def band_differences(case, slot, band, actual, expected, against):
    """A Difference if the band's bits (uint32 arrays of the band's rows) differ, else None."""
    differs = actual != expected
    if not differs.any():
        return None
    row, column = (int(v) for v in np.argwhere(differs)[0])
    differing_lookups = len(np.unique(_lookup_ids(case, band)[differs]))
    known = _known_cause(case, band, against, actual[differs], expected[differs])
    return Difference(case, slot, band, against, differing_lookups, lookups_in(case, band),
                      _example(case, band, row, column, int(expected[row, column]), int(actual[row, column])), known)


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
    names = ", ".join(case.band_name(b) for b in bands)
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
    return defaultdict(int)


@dataclass
class Campaign:
    """Counts by (target, band name): a 2D band's BANDS name, the other targets' lookup (and offset)."""
    cases: int = 0
    lookups: dict = field(default_factory=_per_band)      # -> lookups compared with llvmpipe
    debugged: dict = field(default_factory=_per_band)     # -> lookups compared with debug mode
    refused: dict = field(default_factory=_per_band)      # -> bands the emulator refused
    refusals: dict = field(default_factory=dict)          # refusal message -> bands
    cases_by_target: dict = field(default_factory=_per_band)
    differences: list = field(default_factory=list)


def run_campaign(indices, seed, per_program, folder, debug_every=10, progress=True, targets=("2D",)):
    """Draws and compares the cases `indices` of `seed`, --per-program at a time; returns the Campaign, with a
    reproducer in `folder` for each case that differs."""
    from tqdm import tqdm
    indices, folder = list(indices), Path(folder)
    pipelines = Pipelines(folder)
    result = Campaign()
    debugged = (lambda case: case.index % debug_every == 0) if debug_every else (lambda case: False)
    with tqdm(total=len(indices), desc="fuzz-textures", unit="case", disable=not progress) as bar:
        for start in range(0, len(indices), per_program):
            batch = [random_case(seed, index, targets) for index in indices[start:start + per_program]]
            found, refused = pipelines.check(batch, debugged)
            for slot, case in enumerate(batch):
                for band in case.bands:
                    key = case.target, case.band_name(band, offset=False)
                    if (slot, band) in refused:
                        result.refused[key] += 1
                        message = refused[slot, band]
                        result.refusals[message] = result.refusals.get(message, 0) + 1
                        continue
                    result.lookups[key] += lookups_in(case, band)
                    result.debugged[key] += lookups_in(case, band) if debugged(case) else 0
            result.differences += found
            for slot in sorted({d.slot for d in found}):
                case = batch[slot]
                bands = sorted({d.band for d in found if d.slot == slot})
                path = folder / f"texture_case_{seed}_{case.index}.py"
                path.write_text(reproducer_source(case, slot, bands))
            result.cases += len(batch)
            for case in batch:
                result.cases_by_target[case.target] += 1
            bar.update(len(batch))
    return result


def report(result, seed, folder):
    """Each differing case, then the campaign's table."""
    lines = []
    for index in sorted({d.case.index for d in result.differences}):
        differences = [d for d in result.differences if d.case.index == index]
        lines.append(f"case {index} (seed {seed}, slot {differences[0].slot}): {differences[0].case.describe()}")
        for d in differences:
            lines.append(f"  {d.case.band_name(d.band)}: {d.lookups} of {d.of} lookups differ from {d.against}; "
                         f"{d.example}" + (f" ({d.known})" if d.known else ""))
        lines.append(f"  reproducer: {Path(folder) / f'texture_case_{seed}_{index}.py'}\n")
    for message, count in sorted(result.refusals.items(), key=lambda item: -item[1]):
        lines.append(f"refused {count} band(s): {message}")
    def row(name, keys):
        found = [d for d in result.differences if d.key in keys]
        counts = [sum(getattr(result, table)[key] for key in keys) for table in ("lookups", "debugged", "refused")]
        counts += [sum(d.lookups for d in found if d.against == against and bool(d.known) == known)
                   for against, known in (("llvmpipe", False), ("llvmpipe", True), ("debug mode", False))]
        return f"{name:42}" + "".join(f"{count:>9}" for count in counts)

    keys = sorted(set(result.lookups) | set(result.refused), key=lambda key: (TARGETS.index(key[0]), key[1]))
    lines.append(f"{'target, band':42}" + "".join(f"{title:>9}" for title in
                                                 ("lookups", "debugged", "refused", "differ", "known", "vs debug")))
    lines += [row(f"{target} {name}", {(target, name)}) for target, name in keys]
    for target in TARGETS:
        if result.cases_by_target.get(target):
            differing = len({d.case.index for d in result.differences if d.case.target == target})
            lines.append(row(f"{target}: {result.cases_by_target[target]} cases, {differing} differ",
                             {key for key in keys if key[0] == target}))
    unknown = len({d.case.index for d in result.differences if not d.known})
    lines.append(f"{result.cases} cases (seed {seed}): {len({d.case.index for d in result.differences})} differ, "
                 f"{unknown} of them not from a known cause")
    return "\n".join(lines)


def configure_parser(p):
    p.add_argument("--cases", type=int, default=1000, help="random cases (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument("--start", type=int, default=0, help="the first case's index (default 0)")
    p.add_argument("--per-program", type=int, default=16, help="cases drawn into one framebuffer (default 16)")
    p.add_argument("--debug-every", type=int, default=10,
                   help="draw every N-th case in debug mode too (default 10; 0: never)")
    p.add_argument("--out", default="fuzz_textures_output", help="where the shaders and reproducers go")
    p.add_argument("--targets", default=",".join(TARGETS),
                   help=f"the targets cases are drawn from (default {','.join(TARGETS)}; 2D alone: the cases "
                        "of a campaign before the other targets)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args):
    targets = tuple(args.targets.split(","))
    if not set(targets) <= set(TARGETS):
        print(f"--targets: {args.targets!r}: give some of {','.join(TARGETS)}")
        return 2
    try:
        result = run_campaign(range(args.start, args.start + args.cases), args.seed, args.per_program, args.out,
                              args.debug_every, not args.no_progress, targets)
    except Exception:
        traceback.print_exc()
        return 2
    print(report(result, args.seed, args.out))
    return 1 if result.differences else 0
