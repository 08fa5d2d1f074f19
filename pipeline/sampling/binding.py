"""What a sampler uniform reads at a draw: the texture on its unit, with the state of the sampler bound to
that unit if there is one (it overrides the texture's own, GL 3.3 section 3.8.2), packed as a TextureView
(texture_state.py declares its fields). Views are cached per texture contents and state, so a draw that
changes nothing packs nothing.

An incomplete texture (GL 3.3 section 3.8.14), or a unit with none, is read as Mesa reads it: through a 1x1
RGBA8 texture holding (0, 0, 0, 255) (main/texobj.c, _mesa_get_fallback_texture), with that texture's own state
(NEAREST, REPEAT) or the sampler object's if one is bound (measured), so lookups give (0, 0, 0, 1),
texelFetch outside its one texel zeros, textureSize (1, 1); an integer sampler gets that texel as float bits,
(0, 0, 0, 0x3F800000) (measured, notes/llvmpipe-sampling-soa.md)."""
import numpy as np

from ..api import constants
from ..api.errors import Error
from ..shading.types import SAMPLERS, component_type
from . import texel_formats
from . import texture_state as ts

_IMAGE_FILTER = {constants.NEAREST: ts.NEAREST, constants.LINEAR: ts.LINEAR,
                 constants.NEAREST_MIPMAP_NEAREST: ts.NEAREST, constants.LINEAR_MIPMAP_NEAREST: ts.LINEAR,
                 constants.NEAREST_MIPMAP_LINEAR: ts.NEAREST, constants.LINEAR_MIPMAP_LINEAR: ts.LINEAR}
_MIP_FILTER = {constants.NEAREST_MIPMAP_NEAREST: ts.MIP_NEAREST, constants.LINEAR_MIPMAP_NEAREST: ts.MIP_NEAREST,
               constants.NEAREST_MIPMAP_LINEAR: ts.MIP_LINEAR, constants.LINEAR_MIPMAP_LINEAR: ts.MIP_LINEAR}
_SWIZZLE_SOURCE = {"R": 0, "G": 1, "B": 2, "A": 3, "0": ts.ZERO, "1": ts.ONE}
# the state of Mesa's fallback texture, with which an incomplete texture is read when no sampler object is
# bound (measured: NEAREST, REPEAT)
_FALLBACK_FILTER = (constants.NEAREST, constants.NEAREST)


def texel_dtype(sampler_type):
    """The type of the texels a sampler type reads: float32 for sampler2D, int32 and uint32 for the integer ones."""
    return {"float": np.float32, "int": np.int32, "uint": np.uint32}[component_type(SAMPLERS[sampler_type][0])]


_TARGET_SAMPLERS = {ts.TEXTURE_CUBE: "samplerCube", ts.TEXTURE_2D_ARRAY: "sampler2DArray", ts.TEXTURE_3D: "sampler3D"}


class SamplerState:
    """The sampling state in effect on a unit: the sampler's there, else the texture's."""

    def __init__(self, texture, sampler, filter_=None):
        source = sampler if sampler is not None else texture
        self.filter = filter_ or source.filter
        wraps = source._wraps() if source is not None else (ts.REPEAT,) * 3
        self.wrap = wraps[:3]
        self.border = tuple(sampler.border_color) if sampler is not None and sampler.border_color else (0.0,) * 4
        self.min_lod, self.max_lod = (sampler.min_lod, sampler.max_lod) if sampler is not None else (-1000.0, 1000.0)
        # the comparison GL has: a sampler object's replaces the texture's (moderngl's '?', its default, is none)
        self.compare = source._compare if source is not None else ts.NO_COMPARE
        self.key = (self.filter, self.wrap, self.border, self.min_lod, self.max_lod, self.compare)

    @property
    def mipmapped(self):
        return self.filter[0] in constants.MIPMAP_FILTERS

    @property
    def image_filters_differ(self):
        """The min and mag filters within a level differ: a lookup chooses between them by its level of detail."""
        return _IMAGE_FILTER[self.filter[0]] != _IMAGE_FILTER[self.filter[1]]


def reading_sampler(texture, compare):
    """The sampler type that reads a texture with the comparison `compare` in effect, or None (an integer cube,
    array or 3D texture, which the emulator has no sampler type for)."""
    if getattr(texture, "samples", 0):
        return {texel_formats.INT: "isampler2DMS", texel_formats.UINT: "usampler2DMS"}.get(texture._format.kind,
                                                                                         "sampler2DMS")
    if texture._format.kind == texel_formats.DEPTH24:
        return "sampler2D" if compare == ts.NO_COMPARE else "sampler2DShadow"
    if texture._target == ts.TEXTURE_2D:
        return texture._format.sampler
    if texture._format.kind in (texel_formats.INT, texel_formats.UINT):
        return None
    return _TARGET_SAMPLERS[texture._target]


def _mipmap_extent(texture):
    """The largest side that levels halve: an array's layers are not."""
    sides = texture._levels[0].shape[-3:-1] if texture._target != ts.TEXTURE_3D else texture._levels[0].shape[:3]
    return max(sides)


def _complete(texture, state):
    """GL 3.3 section 3.8.14: an integer texture filters with NEAREST only; a mipmap filter needs every level
    from the base to the last (levels = 1 + floor(log2(largest side)), as far as the max level allows)."""
    if getattr(texture, "samples", 0):
        return True                                    # read by texelFetch only: no filter, no levels
    if texture._format.kind in (texel_formats.INT, texel_formats.UINT) and \
            (state.filter[1] != constants.NEAREST or state.filter[0] not in (constants.NEAREST,
                                                                             constants.NEAREST_MIPMAP_NEAREST)):
        return False
    if state.mipmapped:
        wanted = min(_mipmap_extent(texture).bit_length() - 1, texture._gl_max_level)
        return len(texture._levels) > wanted
    return True


class _Fallback:
    """Mesa's stand-in for an incomplete texture: 1x1 RGBA8 (0, 0, 0, 255), one image per face for a cube; for
    an integer sampler, the same texel's float bits."""

    def __init__(self, sampler_type):
        if texel_dtype(sampler_type) == np.float32:
            self._format, texel = texel_formats.FORMATS["f1"], (0, 0, 0, 255)
        else:
            self._format = texel_formats.FORMATS["i4" if texel_dtype(sampler_type) == np.int32 else "u4"]
            texel = (0, 0, 0, np.float32(1.0).view(np.int32))
        target = SAMPLERS[sampler_type].target
        self._target = {"cube": ts.TEXTURE_CUBE, "array": ts.TEXTURE_2D_ARRAY, "3D": ts.TEXTURE_3D}.get(target,
                                                                                                     ts.TEXTURE_2D)
        images = ts.CUBE_FACES if self._target == ts.TEXTURE_CUBE else 1
        level = np.array(texel, self._format.storage).reshape(1, 1, 4)
        self._levels = [level if self._target == ts.TEXTURE_2D else np.repeat(level[None], images, axis=0)]
        self.size, self.components, self.swizzle = (1, 1), 4, "RGBA"
        self._base_level, self._gl_max_level = 0, 1000


class _SamplesAsLayers:
    """A multisampled texture as the view reads it: one level whose layers are its samples."""

    def __init__(self, texture):
        self._format, self.components, self.swizzle = texture._format, texture.components, texture.swizzle
        self._target, self._base_level, self._gl_max_level = ts.TEXTURE_2D_MULTISAMPLE, 0, 0
        self._levels = [np.ascontiguousarray(np.moveaxis(texture._levels[0], 2, 0))]


def _border(texel_format, border):
    """The border colour as llvmpipe converts it for the format (lp_build_clamp_border_color,
    lp_setup.c): (floats, int bits)."""
    floats = np.array(border, np.float32)
    bits = np.zeros(4, np.int32)
    if texel_format.kind == texel_formats.UNORM8:              # max(b, 0) then min(b, 1) under DAZ: a NaN or a
        normal = np.abs(floats) >= np.finfo(np.float32).tiny     # denormal gives 0
        floats = np.where(normal & (floats > 0), np.where(floats < 1, floats, np.float32(1)), np.float32(0))
    elif texel_format.kind in (texel_formats.INT, texel_formats.UINT):
        words = floats.view(np.int32).astype(np.int64)
        width = np.dtype(texel_format.storage).itemsize * 8
        if width < 32 and texel_format.kind == texel_formats.UINT:
            words = np.minimum(words & 0xFFFFFFFF, (1 << width) - 1)
        elif width < 32:
            words = np.clip(words, -(1 << (width - 1)), (1 << (width - 1)) - 1)
        bits = (words & 0xFFFFFFFF).astype(np.uint32).view(np.int32)
    return floats, bits


def _pack(texture, state, fallback, view_class=ts.TextureView):
    texels, offsets = texel_formats.sampled_copy(texture._levels, texture._format)
    levels = len(texture._levels)
    ints = np.zeros(ts.LEVEL_TABLE + ts.LEVEL_FIELDS * levels, np.int32)
    ints[ts.TARGET] = texture._target
    ints[ts.FORMAT] = texture._format.kind
    ints[ts.LEVELS] = levels
    ints[ts.BASE_LEVEL] = texture._base_level
    ints[ts.LAST_LEVEL] = min(levels - 1, texture._gl_max_level)   # the view's: texelFetch reads every level
    # a cube's s and t wrap CLAMP_TO_EDGE whatever is set (lp_bld_sample_soa.c:3478-3492)
    wraps = (ts.CLAMP_TO_EDGE,) * 2 + state.wrap[2:] if texture._target == ts.TEXTURE_CUBE else state.wrap
    ints[ts.WRAP_S], ints[ts.WRAP_T], ints[ts.WRAP_R] = wraps
    filters = (constants.NEAREST, constants.NEAREST) if fallback and texture._format.kind != texel_formats.UNORM8 \
        else state.filter
    ints[ts.MIN_FILTER] = _IMAGE_FILTER[filters[0]]
    ints[ts.MAG_FILTER] = _IMAGE_FILTER[filters[1]]
    ints[ts.MIP_FILTER] = _MIP_FILTER.get(filters[0], ts.MIP_NONE)
    ints[ts.COMPARE] = state.compare
    ints[ts.EIGHT_BIT] = eight_bit_path(texture._format, ints)
    defaults = (ts.ZERO, ts.ZERO, ts.ONE)                    # GL: a missing G or B reads 0, a missing A 1
    for k, letter in enumerate(texture.swizzle):
        source = _SWIZZLE_SOURCE[letter]
        if 0 < source < 4 and source >= texture.components:
            source = defaults[source - 1]
        ints[ts.SWIZZLE_R + k] = source
    floats = np.zeros(ts.FLOAT_FIELDS, np.float32)
    floats[ts.BORDER_R:ts.BORDER_A + 1], ints[ts.BORDER_BITS_R:ts.BORDER_BITS_A + 1] = \
        _border(texture._format, state.border)
    for level, (offset, array) in enumerate(zip(offsets, texture._levels)):
        row = ts.LEVEL_TABLE + ts.LEVEL_FIELDS * level
        height, width = array.shape[-3:-1]
        ints[row:row + ts.LEVEL_FIELDS] = (offset, width, height, array.shape[0] if array.ndim == 4 else 1)
    # the lod state: Mesa keeps max(min lod, 0) (main/samplerobj.c:694, MAX2) and the max lod as given (709);
    # llvmpipe derives its flags only when a lookup computes a lod, with a mip filter or different min and mag
    # filters (lp_bld_sample.c:205-234); 15 = PIPE_MAX_TEXTURE_LEVELS - 1. moderngl sets no lod bias.
    min_lod, max_lod = np.float32(state.min_lod), np.float32(state.max_lod)
    min_lod = min_lod if min_lod > 0 else np.float32(0.0)
    floats[ts.MIN_LOD], floats[ts.MAX_LOD], floats[ts.LOD_BIAS] = min_lod, max_lod, 0.0
    if ints[ts.MIP_FILTER] != ts.MIP_NONE or ints[ts.MIN_FILTER] != ints[ts.MAG_FILTER]:
        equal = min_lod == max_lod
        ints[ts.MIN_MAX_LOD_EQUAL] = equal
        ints[ts.APPLY_MIN_LOD] = not equal and min_lod > 0
        ints[ts.APPLY_MAX_LOD] = not equal and max_lod < 15
    return view_class(texels, ints, floats)


def eight_bit_path(texel_format, ints):
    """Whether llvmpipe filters through its 8-bit AoS path (lp_bld_sample_soa.c:3739-3766, use_aos): an 8-bit
    unorm format with REPEAT or CLAMP_TO_EDGE wraps (r's too in 3D), no comparison, and on a seamless cube no
    LINEAR filter (notes/llvmpipe-sampling-aos.md, -cube-array-3d-shadow.md section 1.4). The lookup's kind
    decides the rest (filtering.lookups)."""
    simple = (ts.REPEAT, ts.CLAMP_TO_EDGE)
    wraps = (ts.WRAP_S, ts.WRAP_T, ts.WRAP_R) if ints[ts.TARGET] == ts.TEXTURE_3D else (ts.WRAP_S, ts.WRAP_T)
    if ints[ts.TARGET] == ts.TEXTURE_CUBE and ts.LINEAR in (ints[ts.MIN_FILTER], ints[ts.MAG_FILTER]):
        return 0
    return int(texel_format.kind == texel_formats.UNORM8 and ints[ts.COMPARE] == ts.NO_COMPARE and
               all(ints[w] in simple for w in wraps))


class UnitBindings:
    """A program's sampler uniforms resolved against the context's units, with the views cached."""

    def __init__(self):
        self._cache = {}

    def view(self, ctx, unit, sampler_type, uniform_name):
        """(view, SamplerState) of the unit for a uniform of `sampler_type`."""
        texture, sampler = ctx._textures.get(unit), ctx._samplers.get(unit)
        given = SamplerState(texture, sampler) if texture is not None or sampler is not None else None
        if texture is not None:
            reader = reading_sampler(texture, given.compare)
            if reader != sampler_type:
                read_by = f"a {reader}" if reader else "no sampler type the emulator has"
                raise Error(f"uniform {uniform_name!r} is a {sampler_type}, but the texture on unit {unit} "
                            f"({_describe(texture, given)}) is read by {read_by}")
        if texture is None and SAMPLERS[sampler_type].target == "ms":
            raise Error(f"uniform {uniform_name!r} is a {sampler_type}, but unit {unit} has no texture: Mesa then "
                        "reads a fallback texture, which the emulator does not do for multisampled samplers")
        complete = texture is not None and _complete(texture, given)
        # an incomplete texture without a sampler object: the fallback texture object's own state
        state = given if complete or sampler is not None else SamplerState(None, None, _FALLBACK_FILTER)
        # the fallback with its own state: every lookup gives its one texel
        state.constant = not complete and sampler is None
        key = (texture, texture.version if texture is not None else None, complete, sampler_type, state.key)
        found = self._cache.get(unit)
        if found is None or found[0] != key:          # the key holds the texture itself: its id could be reused
            if not complete and SAMPLERS[sampler_type].target == "shadow":
                raise Error(f"uniform {uniform_name!r}: the texture on unit {unit} is "
                            f"{'incomplete (GL 3.3 section 3.8.14)' if texture is not None else 'missing'}: Mesa "
                            "then compares with a fallback texture, which the emulator does not do")
            source = texture if complete else _Fallback(sampler_type)
            if getattr(source, "samples", 0):
                source = _SamplesAsLayers(source)
            if not complete and texel_dtype(sampler_type) != np.float32 and (
                    ts.CLAMP_TO_BORDER in state.wrap or state.filter != _FALLBACK_FILTER):
                raise Error(f"uniform {uniform_name!r}: the texture on unit {unit} is incomplete (GL 3.3 section "
                            f"3.8.14) and the sampler there filters with {state.filter}: Mesa then samples its "
                            "fallback texture through the float path, which the emulator does not do for an "
                            "integer sampler")
            view_class = ts.VIEWS[SAMPLERS[sampler_type].target]
            found = self._cache[unit] = (key, _pack(source, state, not complete, view_class), state)
        return found[1], found[2]


def _describe(texture, state):
    kind = {ts.TEXTURE_CUBE: "cube map", ts.TEXTURE_2D_ARRAY: "2D array", ts.TEXTURE_3D: "3D texture"}.get(
        texture._target, "multisampled 2D texture" if getattr(texture, "samples", 0) else "2D texture")
    if getattr(texture, "samples", 0) and texture._format.kind == texel_formats.DEPTH24:
        return "a multisampled depth texture"
    if texture._format.kind == texel_formats.DEPTH24:
        return "a depth texture " + ("with a compare_func" if state.compare != ts.NO_COMPARE else
                                     "without a compare_func")
    return f"a {kind} of dtype {texture.dtype!r}"
