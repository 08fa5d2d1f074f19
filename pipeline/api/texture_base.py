"""What every moderngl texture object shares (Texture, TextureCube, TextureArray, Texture3D and the depth
texture): the bytes moderngl takes and gives (rows padded to the alignment), the checks of its arguments,
and the state the sampling code reads.

The storage every texture keeps, which sampling.binding reads:
  _target       sampling.texture_state TEXTURE_2D, TEXTURE_CUBE, TEXTURE_2D_ARRAY or TEXTURE_3D
  _format       a sampling.texel_formats.TexelFormat (DEPTH_FORMAT for a depth texture)
  _levels       one NumPy array per mip level, row 0 at t = 0 as GL stores it: (height, width, components)
                in 2D; (6, height, width, components) for a cube, faces +X, -X, +Y, -Y, +Z, -Z; (layers,
                height, width, components) for an array; (depth, height, width, components) in 3D
  _base_level, _gl_max_level   GL_TEXTURE_BASE_LEVEL and GL_TEXTURE_MAX_LEVEL (build_mipmaps sets them)
  version       bumped by every change of texels or state: the bindings are cached by it
  _wraps()      the wrap modes GL has along s, t and r (what repeat_x, _y, _z report may differ: a depth
                texture reports False, False while GL has REPEAT, moderngl.cpp:3977)
  _compare      the comparison GL has (texture_state NO_COMPARE, or NEVER to ALWAYS)
and filter, swizzle, compare_func ('' when there is none), repeat_x, repeat_y (repeat_z on 3D)."""
import numpy as np

from ..sampling import mipmaps, texel_formats
from ..sampling import texture_state as ts
from . import constants
from .errors import Error
from .strict import StrictAttributes

_ALIGNMENTS = (1, 2, 4, 8)
SWIZZLE_LETTERS = "RGBA01"
# moderngl's compare_func strings (moderngl.cpp:459-469) and the comparison each sets
COMPARE_FUNCS = {"<=": ts.LEQUAL, "<": ts.LESS, ">=": ts.GEQUAL, ">": ts.GREATER, "==": ts.EQUAL,
                 "!=": ts.NOTEQUAL, "0": ts.NEVER, "1": ts.ALWAYS}


def expected_size(width, height, components, texel_format, alignment, layers=1):
    """Bytes of `layers` width x height images with rows padded to `alignment`, as moderngl computes them
    (moderngl.cpp:3735-3737 and the same lines in every creator, write and read)."""
    row = width * components * np.dtype(texel_format.storage).itemsize
    return (row + alignment - 1) // alignment * alignment * height * layers


def check_alignment(alignment, what):
    if alignment not in _ALIGNMENTS:
        raise Error(f"{what}: the alignment must be 1, 2, 4 or 8, not {alignment!r}")


def check_size(data, expected, what, described):
    """moderngl's "data size mismatch given != expected" (moderngl.cpp:3752 and the like)."""
    if len(data) != expected:
        raise Error(f"{what}: data size mismatch {len(data)} != {expected} ({described})")


def unpack_rows(data, width, height, components, texel_format, alignment, layers=None):
    """Tightly packed texels (height, width, components), or (layers, height, width, components), from rows
    padded to `alignment`."""
    item = np.dtype(texel_format.storage).itemsize
    row = width * components * item
    padded = (row + alignment - 1) // alignment * alignment
    rows = np.frombuffer(data, np.uint8).reshape(-1, padded)[:, :row]
    shape = (height, width, components) if layers is None else (layers, height, width, components)
    return np.ascontiguousarray(rows).view(texel_format.storage).reshape(shape)


def pack_rows(texels, alignment):
    """Bytes of texels (..., height, width, components), each row padded with zeros to `alignment`."""
    rows = np.ascontiguousarray(texels).view(np.uint8).reshape(-1, texels.shape[-2] * texels.shape[-1]
                                                                * texels.dtype.itemsize)
    padded = (rows.shape[1] + alignment - 1) // alignment * alignment
    if padded != rows.shape[1]:
        rows = np.concatenate([rows, np.zeros((rows.shape[0], padded - rows.shape[1]), np.uint8)], axis=1)
    return rows.tobytes()


def parse_rect(viewport, width, height, what, image=None):
    """moderngl's parse_rect (moderngl.cpp:137-165): None, (width, height) or (x, y, width, height); checked
    against the image, which moderngl leaves to GL (GL_INVALID_VALUE, nothing written)."""
    if viewport is None:
        return 0, 0, width, height
    viewport = tuple(viewport)
    if len(viewport) == 2:
        viewport = (0, 0) + viewport
    if len(viewport) != 4 or not all(isinstance(v, (int, np.integer)) for v in viewport):
        raise Error(f"{what}: wrong values in the viewport {viewport!r} (give (width, height) or "
                    "(x, y, width, height))")
    x, y, w, h = (int(v) for v in viewport)
    if x < 0 or y < 0 or w < 0 or h < 0 or x + w > width or y + h > height:
        raise Error(f"{what}: the viewport {(x, y, w, h)} is outside {image or f'the {width}x{height} image'}")
    return x, y, w, h


def parse_box(viewport, width, height, depth, what, third="depth"):
    """moderngl's parse_cube (moderngl.cpp:182-213): None, (width, height, depth) or (x, y, z, width, height,
    depth); checked against the image, which moderngl leaves to GL."""
    if viewport is None:
        return 0, 0, 0, width, height, depth
    viewport = tuple(viewport)
    if len(viewport) == 3:
        viewport = (0, 0, 0) + viewport
    if len(viewport) != 6 or not all(isinstance(v, (int, np.integer)) for v in viewport):
        raise Error(f"{what}: wrong values in the viewport {viewport!r} (give (width, height, {third}) or "
                    f"(x, y, z, width, height, {third}))")
    x, y, z, w, h, d = (int(v) for v in viewport)
    if min(x, y, z, w, h, d) < 0 or x + w > width or y + h > height or z + d > depth:
        raise Error(f"{what}: the viewport {(x, y, z, w, h, d)} is outside the {width}x{height}x{depth} image "
                    f"({third} {depth})")
    return x, y, z, w, h, d


def copy_into(buffer, data, write_offset, what):
    """read_into's copy: a pipeline Buffer is written at write_offset; anything else must be a writable
    buffer big enough ("the buffer is too small", moderngl.cpp:4186)."""
    if hasattr(buffer, "write") and hasattr(buffer, "orphan"):      # a pipeline Buffer
        buffer.write(data, offset=write_offset)
        return
    view = memoryview(buffer).cast("B")
    if write_offset + len(data) > len(view):
        raise Error(f"{what}: the buffer is too small: {len(data)} bytes at offset {write_offset} do not fit "
                    f"in {len(view)}")
    view[write_offset:write_offset + len(data)] = data


_IMAGE_FILTERS = (constants.NEAREST, constants.LINEAR)
_MIN_FILTERS = _IMAGE_FILTERS + constants.MIPMAP_FILTERS


def check_filter(value, what):
    try:
        minifying, magnifying = (int(v) for v in value)
    except (TypeError, ValueError):
        raise Error(f"{what}: give (min filter, mag filter), not {value!r}") from None
    if minifying not in _MIN_FILTERS:
        raise Error(f"{what}: {minifying:#x} is not a min filter (NEAREST, LINEAR or a mipmap filter)")
    if magnifying not in _IMAGE_FILTERS:
        raise Error(f"{what}: {magnifying:#x} is not a mag filter (NEAREST or LINEAR)")
    return minifying, magnifying


def check_repeat(value, what):
    if value is not True and value is not False:          # moderngl takes only True and False
        raise Error(f"{what}: give True (GL_REPEAT) or False (GL_CLAMP_TO_EDGE), not {value!r}")
    return value


def check_anisotropy(value, what):
    if float(value) > 1.0:
        raise Error(f"{what}: anisotropic filtering ({value}) is not supported by the emulator (use 1.0)")
    return max(float(value), 1.0)


def check_components(components, what):
    if components not in (1, 2, 3, 4):
        raise Error(f"{what}: the components must be 1, 2, 3 or 4, not {components!r}")


class TextureBase(StrictAttributes):
    _PUBLIC = ("ctx", "extra", "version")

    """The state and methods every texture object has. A subclass sets _target and _what (its name in
    messages), calls _start, and gives write, read and read_into with moderngl's arguments for its kind."""

    _target = ts.TEXTURE_2D
    _what = "texture"
    _compare = ts.NO_COMPARE          # GL_TEXTURE_COMPARE_MODE/FUNC as GL has them (a depth texture's may differ
                                      # from what compare_func reports: a depth cube's)

    def _start(self, ctx, components, texel_format, dtype, level0, repeat=(True, True, True)):
        """moderngl's creation: level 0, filter (LINEAR, LINEAR) for f1/f2/f4 or (NEAREST, NEAREST) for the
        integer dtypes (moderngl.cpp:3789-3795, 4758-4764, 5384-5390, 6042-6048), GL's REPEAT wraps, swizzle
        RGBA, BASE_LEVEL 0 and MAX_LEVEL 1000; moderngl's max_level 0 (the highest level read and write
        accept until build_mipmaps)."""
        self.ctx = ctx
        self.extra = None
        self._components = components
        self._format = texel_format
        self._dtype = dtype
        self._levels = [level0]
        self._max_level = 0
        self._base_level, self._gl_max_level = 0, 1000
        self.version = 0
        linear = texel_format.kind in (texel_formats.UNORM8, texel_formats.FLOAT, texel_formats.DEPTH24)
        self._filter = (constants.LINEAR, constants.LINEAR) if linear else (constants.NEAREST, constants.NEAREST)
        self._repeat = list(repeat)                          # what repeat_x, _y, _z report
        self._wrap = [ts.REPEAT, ts.REPEAT, ts.REPEAT]       # what GL has
        self._swizzle = "RGBA"
        self._anisotropy = 0.0                               # what moderngl reports until it is set

    # -- what it is
    size = property(lambda self: self._size)
    components = property(lambda self: self._components)
    dtype = property(lambda self: self._dtype)

    # -- sampling state
    def _touched(self):
        """moderngl binds the texture to its default unit (31) for every call that creates, reads, writes or
        changes it, and leaves it there: a sampler uniform set to 31 then reads the last texture touched."""
        self.ctx._bind_texture(constants.DEFAULT_TEXTURE_UNIT, self)

    def _changed(self):
        self.version += 1
        self._touched()

    def _wraps(self):
        """The wrap modes in effect along s, t and r (sampling.texture_state codes)."""
        return tuple(self._wrap)

    @property
    def filter(self):
        return self._filter

    @filter.setter
    def filter(self, value):
        self._filter = check_filter(value, f"{self._what}.filter")
        self._changed()

    @property
    def swizzle(self):
        return self._swizzle

    @swizzle.setter
    def swizzle(self, value):
        """moderngl.cpp:4523-4606: 1 to 4 letters of RGBA01 (any case); letter i sets channel i, the channels
        a shorter string does not give keep theirs."""
        if not isinstance(value, str) or not 1 <= len(value) <= 4 or any(c not in SWIZZLE_LETTERS for c in value.upper()):
            raise Error(f"{self._what}.swizzle: {value!r} is not a swizzle (1 to 4 of R, G, B, A, 0, 1; a shorter "
                        "one sets the first channels)")
        self._swizzle = (value.upper() + self._swizzle[len(value):])
        self._changed()

    @property
    def compare_func(self):
        return ""

    @compare_func.setter
    def compare_func(self, value):
        if value not in ("", None):
            raise Error(f"{self._what}.compare_func: only depth textures have compare_func")

    # -- mipmaps
    def build_mipmaps(self, base=0, max_level=1000):
        """moderngl's build_mipmaps (moderngl.cpp:4374-4414, 5046-5086, 5695-5735, the cube's): GL_TEXTURE_
        BASE_LEVEL = base, GL_TEXTURE_MAX_LEVEL = max_level, glGenerateMipmap (sampling.mipmaps), then the
        filter (LINEAR_MIPMAP_LINEAR, LINEAR), even for an integer texture, which glGenerateMipmap refuses and
        the filter makes incomplete."""
        what = f"{self._what}.build_mipmaps"
        if base < 0 or max_level < 0:
            raise Error(f"{what}: base ({base!r}) and max_level ({max_level!r}) must be at least 0")
        if base > self._max_level:
            raise Error(f"{what}: invalid base {base!r} (moderngl allows up to the max_level of the last "
                        f"build_mipmaps, {self._max_level})")
        self._base_level, self._gl_max_level = base, max_level
        self._levels = mipmaps.generate(self._levels, base, max_level, self._format, self._target)
        self._filter = (constants.LINEAR_MIPMAP_LINEAR, constants.LINEAR)
        self._max_level = max_level
        self._changed()

    # -- binding
    def use(self, location=0):
        self.ctx._bind_texture(location, self)

    def release(self):
        self.ctx._unbind_texture(self)


def repeat_property(axis, k):
    """repeat_x, _y or _z: True sets GL_REPEAT along that axis, False GL_CLAMP_TO_EDGE (moderngl.cpp:4449-4499);
    only the objects True and False are taken."""
    def get(self):
        return self._repeat[k]

    def set(self, value):
        self._repeat[k] = check_repeat(value, f"{self._what}.repeat_{axis}")
        self._wrap[k] = ts.REPEAT if value else ts.CLAMP_TO_EDGE
        self._changed()
    return property(get, set, doc=f"True: GL_REPEAT along {axis}; False: GL_CLAMP_TO_EDGE")


def anisotropy_property():
    """moderngl stores min(max(v, 1), max_anisotropy) (moderngl.cpp:4645-4661); the emulator filters without
    anisotropy, so more than 1 is refused."""
    def get(self):
        return self._anisotropy

    def set(self, value):
        self._anisotropy = check_anisotropy(value, f"{self._what}.anisotropy")
        self._changed()
    return property(get, set)


def depth_compare_property():
    """A depth texture's compare_func (moderngl.cpp:4608-4643): one of '<=' '<' '>=' '>' '==' '!=' '0' '1' sets
    GL_COMPARE_REF_TO_TEXTURE with that function (_compare); any other string ('' too) turns comparison off,
    which moderngl then reports as '?' and the emulator as ''."""
    def get(self):
        return self._compare_func

    def set(self, value):
        if not isinstance(value, str):
            raise Error(f"{self._what}.compare_func: give a string ('<=', '<', '>=', '>', '==', '!=', '0', '1', "
                        f"or '' for none), not {value!r}")
        self._compare = COMPARE_FUNCS.get(value, ts.NO_COMPARE)
        self._compare_func = value if value in COMPARE_FUNCS else ""
        self._changed()
    return property(get, set)


def depth_swizzle_property():
    """A depth texture's swizzle: GL's RGBA, which moderngl neither reports nor lets be set ("cannot set swizzle
    for depth textures", moderngl.cpp:4523-4606)."""
    def get(self):
        return self._swizzle

    def set(self, value):
        raise Error(f"{self._what}.swizzle: cannot set swizzle for depth textures")
    return property(get, set)
