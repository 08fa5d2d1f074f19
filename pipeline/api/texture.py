"""moderngl.Texture: a 2D texture's levels, its sampling state, and use(location) to bind it to a unit."""
import numpy as np

from ..fragment.render_targets import RenderTarget
from ..sampling import texel_formats
from ..sampling import texture_state as ts
from .errors import Error, as_bytes
from .renderbuffer import stored_samples
from .texture_base import (TextureBase, anisotropy_property, check_alignment, check_components, check_size,
                           copy_into, expected_size, pack_rows, parse_rect, repeat_property, unpack_rows)


class Texture(TextureBase):
    """A 2D texture (ctx.texture): row 0 of its data is GL's t = 0. Its state, as moderngl sets it: filter
    (LINEAR, LINEAR), or (NEAREST, NEAREST) for an integer dtype; repeat_x and repeat_y True (GL_REPEAT;
    False is GL_CLAMP_TO_EDGE); swizzle 'RGBA'; no comparison; level 0 only until build_mipmaps. A
    texture of any format can be a framebuffer's colour attachment (its level 0)."""

    _target = ts.TEXTURE_2D
    _what = "texture"

    def __init__(self, ctx, size, components, data=None, samples=0, alignment=1, dtype="f1"):
        width, height = (int(v) for v in size)
        check_components(components, "texture")
        stored = stored_samples(samples)
        if samples and data is not None:
            raise Error("multisample textures are not writable directly")      # moderngl's
        check_alignment(alignment, "texture")
        texel_format = texel_formats.texel_format(dtype, "texture")
        if width < 1 or height < 1:
            raise Error(f"texture: the size must be at least 1x1, not {width}x{height}")
        self._size = (width, height)
        self._samples = samples
        self._start(ctx, components, texel_format, dtype,
                    np.zeros((height, width) + stored + (components,), texel_format.storage))
        if data is not None:
            self.write(data, alignment=alignment)
        self._touched()

    # -- what it is
    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    samples = property(lambda self: self._samples)   # as asked for; 1, 2 and 4 all store 4 (renderbuffer.py)
    depth = property(lambda self: False)
    repeat_x = repeat_property("x", 0)
    repeat_y = repeat_property("y", 1)
    anisotropy = anisotropy_property()

    # -- as a framebuffer attachment
    @property
    def array(self):
        """Level 0 (height, width, components) itself, (height, width, 4 samples, components) if multisampled:
        what a framebuffer draws into and reads."""
        return self._levels[0]

    @property
    def render_target(self):
        """Its format as the fragment loop writes it, into level 0."""
        return RenderTarget(self._dtype, self._components)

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

    def _viewport(self, viewport, level, what):
        level_width, level_height = self._level_size(level)
        return parse_rect(viewport, level_width, level_height, what,
                          f"level {level} ({level_width}x{level_height})")

    def _texels_in(self, data, width, height, alignment, what):
        """The texels of write's data for a width x height viewport, as the level stores them."""
        data = as_bytes(data)
        check_size(data, expected_size(width, height, self._components, self._format, alignment), what,
                   f"{width}x{height}, {self._components} components of {self._dtype!r}, rows aligned to "
                   f"{alignment}")
        return unpack_rows(data, width, height, self._components, self._format, alignment)

    def _bytes_out(self, level, alignment):
        return pack_rows(self._levels[level], alignment)

    def write(self, data, viewport=None, level=0, alignment=1):
        """Writes texels into a level, or into the viewport (x, y, width, height) or (width, height) of it."""
        if self._samples:
            raise Error("multisample textures cannot be written directly")    # moderngl's
        self._check_level(level, "texture.write")
        check_alignment(alignment, "texture.write")
        x, y, width, height = self._viewport(viewport, level, "texture.write")
        self._levels[level][y:y + height, x:x + width] = self._texels_in(data, width, height, alignment,
                                                                        "texture.write")
        self._changed()

    def read(self, level=0, alignment=1):
        if self._samples:
            raise Error("multisample textures cannot be read directly")       # moderngl's
        self.ctx._flushed()
        self._touched()
        self._check_level(level, "texture.read")
        check_alignment(alignment, "texture.read")
        return self._bytes_out(level, alignment)

    def build_mipmaps(self, base=0, max_level=1000):
        if self._samples:
            raise Error("texture.build_mipmaps: a multisample texture has no mipmaps (GL_INVALID_OPERATION)")
        super().build_mipmaps(base, max_level)

    def read_into(self, buffer, level=0, alignment=1, write_offset=0):
        copy_into(buffer, self.read(level, alignment), write_offset, "texture.read_into")


