"""moderngl.Texture: a 2D texture's levels, its sampling state, and use(location) to bind it to a unit."""
import numpy as np

from ..sampling import mipmaps, texel_formats
from . import constants
from .errors import Error, as_bytes

_ALIGNMENTS = (1, 2, 4, 8)
SWIZZLE_LETTERS = "RGBA01"


def expected_size(width, height, components, texel_format, alignment):
    """Bytes of a width x height image with rows padded to `alignment`, as moderngl computes them."""
    row = width * components * np.dtype(texel_format.storage).itemsize
    return (row + alignment - 1) // alignment * alignment * height


def check_alignment(alignment, what):
    if alignment not in _ALIGNMENTS:
        raise Error(f"{what}: the alignment must be 1, 2, 4 or 8, not {alignment!r}")


def unpack_rows(data, width, height, components, texel_format, alignment):
    """Tightly packed texels (height, width, components) from rows padded to `alignment`."""
    item = np.dtype(texel_format.storage).itemsize
    row = width * components * item
    padded = (row + alignment - 1) // alignment * alignment
    rows = np.frombuffer(data, np.uint8).reshape(height, padded)[:, :row]
    return np.ascontiguousarray(rows).view(texel_format.storage).reshape(height, width, components)


def pack_rows(texels, alignment):
    """Bytes of texels (height, width, components), each row padded with zeros to `alignment`."""
    height = texels.shape[0]
    rows = np.ascontiguousarray(texels).view(np.uint8).reshape(height, -1)
    padded = (rows.shape[1] + alignment - 1) // alignment * alignment
    if padded != rows.shape[1]:
        rows = np.concatenate([rows, np.zeros((height, padded - rows.shape[1]), np.uint8)], axis=1)
    return rows.tobytes()


class Texture:
    """A 2D texture (ctx.texture): row 0 of its data is GL's t = 0. Its state, as moderngl sets it: filter
    (LINEAR, LINEAR), or (NEAREST, NEAREST) for an integer dtype; repeat_x and repeat_y True (GL_REPEAT;
    False is GL_CLAMP_TO_EDGE); swizzle 'RGBA'; no comparison; level 0 only until build_mipmaps."""

    def __init__(self, ctx, size, components, data=None, samples=0, alignment=1, dtype="f1"):
        width, height = (int(v) for v in size)
        if components not in (1, 2, 3, 4):
            raise Error(f"texture: the components must be 1, 2, 3 or 4, not {components!r}")
        if samples:
            raise Error("texture: multisample textures (samples > 0) are not supported by the emulator")
        check_alignment(alignment, "texture")
        self._format = texel_formats.texel_format(dtype, "texture")
        if width < 1 or height < 1:
            raise Error(f"texture: the size must be at least 1x1, not {width}x{height}")
        self.ctx = ctx
        self.extra = None
        self._size = (width, height)
        self._components = components
        self._dtype = dtype
        self._levels = [np.zeros((height, width, components), self._format.storage)]
        self._max_level = 0                  # moderngl's: the last build_mipmaps' max_level, the highest
                                             # level read and write accept
        self._base_level, self._gl_max_level = 0, 1000
        self.version = 0                     # bumped by every change of texels or state: bindings are cached
        linear = self._format.kind in (texel_formats.UNORM8, texel_formats.FLOAT)
        self._filter = (constants.LINEAR, constants.LINEAR) if linear else (constants.NEAREST, constants.NEAREST)
        self._repeat = [True, True]
        self._swizzle = "RGBA"
        self._anisotropy = 0.0               # what moderngl reports until it is set
        if data is not None:
            self.write(data, alignment=alignment)
        self._touched()

    # -- what it is
    size = property(lambda self: self._size)
    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    components = property(lambda self: self._components)
    dtype = property(lambda self: self._dtype)
    samples = property(lambda self: 0)
    depth = property(lambda self: False)

    # -- sampling state
    def _touched(self):
        """moderngl binds the texture to its default unit (31) for every call that creates, reads, writes or
        changes it, and leaves it there: a sampler uniform set to 31 then reads the last texture touched."""
        self.ctx._bind_texture(constants.DEFAULT_TEXTURE_UNIT, self)

    def _changed(self):
        self.version += 1
        self._touched()

    @property
    def filter(self):
        return self._filter

    @filter.setter
    def filter(self, value):
        self._filter = check_filter(value, "texture.filter")
        self._changed()

    @property
    def repeat_x(self):
        return self._repeat[0]

    @repeat_x.setter
    def repeat_x(self, value):
        self._repeat[0] = check_repeat(value, "texture.repeat_x")
        self._changed()

    @property
    def repeat_y(self):
        return self._repeat[1]

    @repeat_y.setter
    def repeat_y(self, value):
        self._repeat[1] = check_repeat(value, "texture.repeat_y")
        self._changed()

    @property
    def swizzle(self):
        return self._swizzle

    @swizzle.setter
    def swizzle(self, value):
        if not isinstance(value, str) or not 1 <= len(value) <= 4 or any(c not in SWIZZLE_LETTERS for c in value.upper()):
            raise Error(f"texture.swizzle: {value!r} is not a swizzle (1 to 4 of R, G, B, A, 0, 1; a shorter one "
                        "sets the first channels)")
        self._swizzle = (value.upper() + self._swizzle[len(value):])
        self._changed()

    @property
    def anisotropy(self):
        return self._anisotropy

    @anisotropy.setter
    def anisotropy(self, value):
        self._anisotropy = check_anisotropy(value, "texture.anisotropy")
        self._changed()

    @property
    def compare_func(self):
        return ""

    @compare_func.setter
    def compare_func(self, value):
        if value not in ("", None):
            raise Error("texture.compare_func: depth comparison is for depth textures, which the emulator does not "
                        "support yet")

    # -- texels
    def _level_size(self, level):
        return max(self._size[0] >> level, 1), max(self._size[1] >> level, 1)

    def _check_level(self, level, what):
        if not isinstance(level, (int, np.integer)) or level < 0 or level > self._max_level:
            raise Error(f"{what}: invalid level {level!r} (the texture has levels 0 to {self._max_level}; "
                        "build_mipmaps makes the others)")
        if level >= len(self._levels):      # moderngl lets it through; GL has no such image and does nothing
            raise Error(f"{what}: level {level} does not exist (build_mipmaps made levels 0 to "
                        f"{len(self._levels) - 1} of this {self._size[0]}x{self._size[1]} texture)")

    def write(self, data, viewport=None, level=0, alignment=1):
        """Writes texels into a level, or into the viewport (x, y, width, height) or (width, height) of it."""
        self._check_level(level, "texture.write")
        check_alignment(alignment, "texture.write")
        level_width, level_height = self._level_size(level)
        if viewport is None:
            x, y, width, height = 0, 0, level_width, level_height
        elif len(viewport) == 2:
            x, y, (width, height) = 0, 0, viewport
        elif len(viewport) == 4:
            x, y, width, height = viewport
        else:
            raise Error(f"texture.write: the viewport must be (width, height) or (x, y, width, height), "
                        f"not {viewport!r}")
        if x < 0 or y < 0 or width < 0 or height < 0 or x + width > level_width or y + height > level_height:
            raise Error(f"texture.write: the viewport {(x, y, width, height)} is outside level {level} "
                        f"({level_width}x{level_height})")
        data = as_bytes(data)
        expected = expected_size(width, height, self._components, self._format, alignment)
        if len(data) != expected:
            raise Error(f"texture.write: data size mismatch {len(data)} != {expected} ({width}x{height}, "
                        f"{self._components} components of {self._dtype!r}, rows aligned to {alignment})")
        self._levels[level][y:y + height, x:x + width] = unpack_rows(data, width, height, self._components,
                                                                     self._format, alignment)
        self._changed()

    def read(self, level=0, alignment=1):
        self._touched()
        self._check_level(level, "texture.read")
        check_alignment(alignment, "texture.read")
        return pack_rows(self._levels[level], alignment)

    def read_into(self, buffer, level=0, alignment=1, write_offset=0):
        data = self.read(level, alignment)
        if hasattr(buffer, "write") and hasattr(buffer, "orphan"):      # a pipeline Buffer
            buffer.write(data, offset=write_offset)
            return
        view = memoryview(buffer).cast("B")
        if write_offset + len(data) > len(view):
            raise Error(f"texture.read_into: {len(data)} bytes at offset {write_offset} do not fit in "
                        f"{len(view)}")
        view[write_offset:write_offset + len(data)] = data

    def build_mipmaps(self, base=0, max_level=1000):
        """moderngl's build_mipmaps: GL_TEXTURE_BASE_LEVEL = base, GL_TEXTURE_MAX_LEVEL = max_level,
        glGenerateMipmap (sampling.mipmaps), then the filter (LINEAR_MIPMAP_LINEAR, LINEAR), even for an
        integer texture, which glGenerateMipmap refuses and the filter makes incomplete. Levels up to
        max_level may then be read and written."""
        if base < 0 or max_level < 0:
            raise Error(f"texture.build_mipmaps: base ({base!r}) and max_level ({max_level!r}) must be at least 0")
        if base > self._max_level:
            raise Error(f"texture.build_mipmaps: invalid base {base!r} (moderngl allows up to the max_level "
                        f"of the last build_mipmaps, {self._max_level})")
        self._base_level, self._gl_max_level = base, max_level
        self._levels = mipmaps.generate(self._levels, base, max_level, self._format)
        self._filter = (constants.LINEAR_MIPMAP_LINEAR, constants.LINEAR)
        self._max_level = max_level
        self._changed()

    # -- binding
    def use(self, location=0):
        self.ctx._bind_texture(location, self)

    def release(self):
        self.ctx._unbind_texture(self)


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
