"""ctx.depth_texture: a moderngl Texture with depth True, GL_DEPTH_COMPONENT24 (moderngl.cpp:3825-3983), which
Mesa stores as Z24 (st_format.c: PIPE_FORMAT_Z24X8_UNORM). It is what a shadow map is drawn into: as a
framebuffer's depth attachment its `array` is its level 0 itself."""
import numpy as np

from ..fragment import pixel_formats
from ..sampling import texel_formats
from ..sampling import texture_state as ts
from . import constants
from .errors import Error, as_bytes
from .renderbuffer import stored_samples
from .texture import Texture
from .texture_base import (check_alignment, check_size, depth_compare_property, depth_swizzle_property,
                           expected_size, pack_rows, unpack_rows)

_F32 = texel_formats.FORMATS["f4"]
_Z24_MAX = np.float32(texel_formats.Z24_MAX)


def float_to_z24(depths):
    """Z24 values of float32 depths as glTexImage2D stores them (main/pack.c _mesa_unpack_depth_span
    l.942-959): CLAMP(d, 0, 1), then (GLuint)(d * 16777215.0f), a float multiply and a truncation; a NaN
    stays NaN through the clamp and becomes 0 (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 2.1)."""
    d = np.asarray(depths, np.float32)
    clamped = np.minimum(np.maximum(d, np.float32(0.0)), np.float32(1.0))
    scaled = np.where(np.isnan(d), np.float32(0.0), clamped * _Z24_MAX)
    return scaled.astype(np.uint32)


class DepthTexture(Texture):
    """moderngl's depth texture: components 1, dtype 'f4' (float32 depths in and out), filter (LINEAR, LINEAR),
    compare_func '<=' (GL_COMPARE_REF_TO_TEXTURE, GL_LEQUAL); repeat_x and repeat_y report False although GL
    keeps GL_REPEAT until they are set (moderngl.cpp:3977-3978; _wraps() gives GL's). Its swizzle cannot be set
    (moderngl: "cannot set swizzle for depth textures"); it reads 'RGBA', GL's default."""

    _what = "depth_texture"

    def __init__(self, ctx, size, data=None, samples=0, alignment=4):
        width, height = (int(v) for v in size)
        stored = stored_samples(samples)
        if samples and data is not None:
            raise Error("multisample textures are not writable directly")      # moderngl's
        check_alignment(alignment, "depth_texture")
        if width < 1 or height < 1:
            raise Error(f"depth_texture: the size must be at least 1x1, not {width}x{height}")
        self._size = (width, height)
        self._samples = samples
        self._start(ctx, 1, texel_formats.DEPTH_FORMAT, "f4", np.zeros((height, width) + stored + (1,), np.uint32),
                    repeat=(False, False, False))
        self._filter = (constants.LINEAR, constants.LINEAR)
        self._compare = ts.LEQUAL
        self._compare_func = "<="
        if data is not None:
            self.write(data, alignment=alignment)
        self._touched()

    depth = property(lambda self: True)

    @property
    def array(self):
        """Level 0's Z24 values (height, width), or (height, width, 4 samples), a view: what a framebuffer's depth
        test reads and writes."""
        level = self._levels[0]
        return level.reshape(level.shape[:-1])

    @property
    def packed(self):
        raise Error("depth_texture: a depth texture is not a colour attachment")

    compare_func = depth_compare_property()
    swizzle = depth_swizzle_property()

    def _texels_in(self, data, width, height, alignment, what):
        data = as_bytes(data)
        check_size(data, expected_size(width, height, 1, _F32, alignment), what,
                   f"{width}x{height} float32 depths, rows aligned to {alignment}")
        return float_to_z24(unpack_rows(data, width, height, 1, _F32, alignment))

    def _bytes_out(self, level, alignment):
        """glGetTexImage(GL_DEPTH_COMPONENT, GL_FLOAT): (float)(z * (1.0 / 0xffffff)) in double (u_format_zs.c)."""
        return pack_rows(pixel_formats.z24_to_float(self._levels[level]), alignment)

    def build_mipmaps(self, base=0, max_level=1000):
        raise Error("depth_texture.build_mipmaps: mipmaps of depth textures are not supported by the emulator")
