"""moderngl.TextureCube (ctx.texture_cube): six square faces per level, +X, -X, +Y, -Y, +Z, -Z (GL_TEXTURE_CUBE_
MAP_POSITIVE_X + face), each with its rows from t = 0 up, as moderngl uploads them (moderngl.cpp:5929-6070)."""
import numpy as np

from ..sampling import texel_formats
from ..sampling import texture_state as ts
from .errors import Error, as_bytes
from .texture_base import (TextureBase, anisotropy_property, check_alignment, check_components, check_size,
                           copy_into, expected_size, pack_rows, parse_rect, unpack_rows)


def check_face(face, what):
    if not isinstance(face, (int, np.integer)) or not 0 <= face < ts.CUBE_FACES:
        raise Error(f"{what}: the face must be 0, 1, 2, 3, 4 or 5 (+X, -X, +Y, -Y, +Z, -Z), not {face!r}")
    return int(face)


class TextureCube(TextureBase):
    """A cube map. moderngl's TextureCube has filter, swizzle, anisotropy and compare_func (the getset list,
    moderngl.cpp:9406), no repeat_x/y/z (GL keeps GL_REPEAT, which cube sampling ignores: llvmpipe forces
    CLAMP_TO_EDGE and moderngl turns seamless cube maps on), no width or height; read and write take a face and
    reach level 0 only."""

    _target = ts.TEXTURE_CUBE
    _what = "texture_cube"
    # as in moderngl, assigning these makes a plain attribute that changes nothing in GL
    repeat_x = True
    repeat_y = True
    anisotropy = anisotropy_property()

    def __init__(self, ctx, size, components, data=None, alignment=1, dtype="f1", texel_format=None):
        width, height = (int(v) for v in size)
        check_components(components, "texture_cube")
        check_alignment(alignment, "texture_cube")
        texel_format = texel_format or texel_formats.texel_format(dtype, "texture_cube")
        if width < 1 or height < 1:
            raise Error(f"texture_cube: the size must be at least 1x1, not {width}x{height}")
        if width != height:
            raise Error(f"texture_cube: the faces must be square, not {width}x{height} (GL_INVALID_VALUE)")
        self._size = (width, height)
        self._start(ctx, components, texel_format, dtype,
                    np.zeros((ts.CUBE_FACES, height, width, components), texel_format.storage))
        if data is not None:
            self._levels[0][...] = self._texels_in(data, width, height, alignment, self._what, ts.CUBE_FACES)
        self._touched()

    # the bytes moderngl takes and gives, and the texels they are: a depth cube's differ
    _data_format = property(lambda self: self._format)

    def _described(self, width, height, alignment):
        return (f"{width}x{height}, {self._components} components of {self._dtype!r}, rows aligned to "
                f"{alignment}")

    def _texels_in(self, data, width, height, alignment, what, faces=None):
        data = as_bytes(data)
        check_size(data, expected_size(width, height, self._components, self._data_format, alignment, faces or 1),
                   what, ("6 faces of " if faces else "") + self._described(width, height, alignment))
        return unpack_rows(data, width, height, self._components, self._data_format, alignment, faces)

    def _bytes_out(self, texels, alignment):
        return pack_rows(texels, alignment)

    def write(self, face, data, viewport=None, alignment=1):
        """Writes texels into level 0 of a face, or into the viewport (x, y, width, height) or (width, height)
        of it (moderngl.cpp MGLTextureCube_write: glTexSubImage2D on POSITIVE_X + face)."""
        face = check_face(face, f"{self._what}.write")
        check_alignment(alignment, f"{self._what}.write")
        x, y, width, height = parse_rect(viewport, *self._size, f"{self._what}.write", f"the {self._size[0]}x"
                                         f"{self._size[1]} face")
        self._levels[0][face, y:y + height, x:x + width] = self._texels_in(data, width, height, alignment,
                                                                           f"{self._what}.write")
        self._changed()

    def read(self, face, alignment=1):
        """Level 0 of a face (glGetTexImage on POSITIVE_X + face)."""
        self._touched()
        face = check_face(face, f"{self._what}.read")
        check_alignment(alignment, f"{self._what}.read")
        return self._bytes_out(self._levels[0][face], alignment)

    def read_into(self, buffer, face, alignment=1, write_offset=0):
        copy_into(buffer, self.read(face, alignment), write_offset, f"{self._what}.read_into")
