"""moderngl.TextureArray (ctx.texture_array): a 2D array texture of `layers` images, layer after layer, each with
its rows from t = 0 up (moderngl.cpp:5288-5414). The layers are never minified."""
import numpy as np

from ..sampling import texel_formats
from ..sampling import texture_state as ts
from .errors import Error, as_bytes
from .texture_base import (TextureBase, anisotropy_property, check_alignment, check_components, check_size,
                           copy_into, expected_size, pack_rows, parse_box, repeat_property, unpack_rows)


class TextureArray(TextureBase):
    """moderngl's TextureArray: repeat_x, repeat_y, filter, swizzle and anisotropy (moderngl.cpp:9385; no
    repeat_z, compare_func or depth); read and write reach level 0 only, write with a viewport (x, y, layer,
    width, height, layers) or (width, height, layers)."""

    _target = ts.TEXTURE_2D_ARRAY
    _what = "texture_array"
    repeat_x = repeat_property("x", 0)
    repeat_y = repeat_property("y", 1)
    anisotropy = anisotropy_property()

    def __init__(self, ctx, size, components, data=None, alignment=1, dtype="f1"):
        width, height, layers = (int(v) for v in size)
        check_components(components, "texture_array")
        check_alignment(alignment, "texture_array")
        texel_format = texel_formats.texel_format(dtype, "texture_array")
        if width < 1 or height < 1 or layers < 1:
            raise Error(f"texture_array: the size must be at least 1x1 with 1 layer, not {width}x{height} with "
                        f"{layers}")
        self._size = (width, height, layers)
        self._start(ctx, components, texel_format, dtype,
                    np.zeros((layers, height, width, components), texel_format.storage))
        if data is not None:
            self.write(data, alignment=alignment)
        self._touched()

    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    layers = property(lambda self: self._size[2])

    def write(self, data, viewport=None, alignment=1):
        """Writes texels into level 0, or into the box (x, y, layer, width, height, layers) or (width, height,
        layers) of it (glTexSubImage3D, moderngl.cpp:5553-5635)."""
        check_alignment(alignment, "texture_array.write")
        x, y, z, width, height, layers = parse_box(viewport, *self._size, "texture_array.write", "layers")
        data = as_bytes(data)
        check_size(data, expected_size(width, height, self._components, self._format, alignment, layers),
                   "texture_array.write", f"{layers} layers of {width}x{height}, {self._components} components of "
                   f"{self._dtype!r}, rows aligned to {alignment}")
        self._levels[0][z:z + layers, y:y + height, x:x + width] = unpack_rows(
            data, width, height, self._components, self._format, alignment, layers)
        self._changed()

    def read(self, alignment=1):
        """Every layer of level 0, one after another."""
        self._touched()
        check_alignment(alignment, "texture_array.read")
        return pack_rows(self._levels[0], alignment)

    def read_into(self, buffer, alignment=1, write_offset=0):
        copy_into(buffer, self.read(alignment), write_offset, "texture_array.read_into")
