"""ctx.depth_texture_cube: a moderngl TextureCube with depth True (moderngl.cpp:6072-6190): six faces of unsized
GL_DEPTH_COMPONENT, which llvmpipe stores as Z24 too (measured, notes/llvmpipe-sampling-cube-array-3d-shadow.md
section 2.1), written and read as float32 depths."""
from ..fragment import pixel_formats
from ..sampling import texel_formats
from ..sampling import texture_state as ts
from .depth_texture import float_to_z24
from .errors import Error
from .texture_base import depth_compare_property, depth_swizzle_property, pack_rows
from .texture_cube import TextureCube


class DepthTextureCube(TextureCube):
    """moderngl's depth cube: components 1, dtype 'f4', filter (LINEAR, LINEAR). moderngl reports compare_func
    '<=' but sets no comparison in GL (GL_TEXTURE_COMPARE_MODE stays GL_NONE, measured): _compare holds GL's,
    NO_COMPARE until compare_func is set. Its swizzle cannot be set (it reads 'RGBA', GL's)."""

    _what = "depth_texture_cube"
    _data_format = texel_formats.FORMATS["f4"]

    def __init__(self, ctx, size, data=None, alignment=4):
        self._compare, self._compare_func = ts.NO_COMPARE, "<="
        super().__init__(ctx, size, 1, data, alignment, "f4", texel_formats.DEPTH_FORMAT)

    depth = property(lambda self: True)

    def _described(self, width, height, alignment):
        return f"{width}x{height} float32 depths, rows aligned to {alignment}"

    def _texels_in(self, data, width, height, alignment, what, faces=None):
        return float_to_z24(super()._texels_in(data, width, height, alignment, what, faces))

    def _bytes_out(self, texels, alignment):
        """glGetTexImage(GL_DEPTH_COMPONENT, GL_FLOAT): (float)(z * (1.0 / 0xffffff)) in double."""
        return pack_rows(pixel_formats.z24_to_float(texels), alignment)

    compare_func = depth_compare_property()
    swizzle = depth_swizzle_property()

    def build_mipmaps(self, base=0, max_level=1000):
        raise Error(f"{self._what}.build_mipmaps: mipmaps of depth textures are not supported by the emulator")
