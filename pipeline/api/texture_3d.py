"""moderngl.Texture3D (ctx.texture3d): a volume, slice z = 0 first, each slice with its rows from t = 0 up
(moderngl.cpp:4663-4788). Its depth is minified like its width and height."""
import numpy as np

from ..sampling import texel_formats
from ..sampling import texture_state as ts
from .errors import Error, as_bytes
from .texture_base import (TextureBase, check_alignment, check_components, check_size, copy_into, expected_size,
                           pack_rows, parse_box, repeat_property, unpack_rows)


class Texture3D(TextureBase):
    """moderngl's Texture3D: repeat_x, repeat_y, repeat_z, filter and swizzle (moderngl.cpp:9364); no anisotropy
    and no compare_func; `depth` is its depth in texels. read and write reach level 0 only, write with a viewport
    (x, y, z, width, height, depth) or (width, height, depth)."""

    _target = ts.TEXTURE_3D
    _what = "texture3d"
    repeat_x = repeat_property("x", 0)
    repeat_y = repeat_property("y", 1)
    repeat_z = repeat_property("z", 2)

    def __init__(self, ctx, size, components, data=None, alignment=1, dtype="f1"):
        width, height, depth = (int(v) for v in size)
        check_components(components, "texture3d")
        check_alignment(alignment, "texture3d")
        texel_format = texel_formats.texel_format(dtype, "texture3d")
        if width < 1 or height < 1 or depth < 1:
            raise Error(f"texture3d: the size must be at least 1x1x1, not {width}x{height}x{depth}")
        self._size = (width, height, depth)
        self._start(ctx, components, texel_format, dtype,
                    np.zeros((depth, height, width, components), texel_format.storage))
        if data is not None:
            self.write(data, alignment=alignment)
        self._touched()

    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    depth = property(lambda self: self._size[2])

    def write(self, data, viewport=None, alignment=1):
        """Writes texels into level 0, or into the box (x, y, z, width, height, depth) or (width, height, depth)
        of it (glTexSubImage3D, moderngl.cpp:4905-4987)."""
        check_alignment(alignment, "texture3d.write")
        x, y, z, width, height, depth = parse_box(viewport, *self._size, "texture3d.write")
        data = as_bytes(data)
        check_size(data, expected_size(width, height, self._components, self._format, alignment, depth),
                   "texture3d.write", f"{width}x{height}x{depth}, {self._components} components of "
                   f"{self._dtype!r}, rows aligned to {alignment}")
        self._levels[0][z:z + depth, y:y + height, x:x + width] = unpack_rows(
            data, width, height, self._components, self._format, alignment, depth)
        self._changed()

    def read(self, alignment=1):
        """Level 0, slice after slice."""
        self._touched()
        check_alignment(alignment, "texture3d.read")
        return pack_rows(self._levels[0], alignment)

    def read_into(self, buffer, alignment=1, write_offset=0):
        copy_into(buffer, self.read(alignment), write_offset, "texture3d.read_into")
