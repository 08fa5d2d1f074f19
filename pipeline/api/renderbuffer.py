"""moderngl.Renderbuffer: colour storage of any of moderngl's formats (1 to 4 components of a dtype), or Z24
depth storage."""
import numpy as np

from ..fragment.render_targets import RenderTarget
from ..sampling import texel_formats
from .errors import Error
from .strict import StrictAttributes
from .texture_base import check_components


class Renderbuffer(StrictAttributes):
    _PUBLIC = ("ctx", "extra", "array")

    def __init__(self, ctx, size, components=4, samples=0, dtype="f1", depth=False):
        width, height = size
        if width < 0 or height < 0:
            raise Error(f"renderbuffer: size must not be negative, got {size}")
        if samples != 0:     # llvmpipe makes samples 1, 2 and 4 all 4x MSAA (notes/llvmpipe-msaa.md section 1)
            raise Error(f"{'depth_renderbuffer' if depth else 'renderbuffer'}: samples={samples!r}: multisampled "
                        "renderbuffers are not supported by the emulator yet (only samples=0; llvmpipe makes "
                        "samples 1, 2 and 4 all 4x)")
        self.ctx = ctx
        self.extra = None
        self._size = (int(width), int(height))
        self._samples = samples
        self._depth = depth
        if depth:
            self._components, self._dtype = 1, "f4"
            self.array = np.zeros((self.height, self.width), np.uint32)
        else:
            check_components(components, "renderbuffer")
            self._components, self._dtype = components, dtype
            storage = texel_formats.texel_format(dtype, "renderbuffer").storage
            self.array = np.zeros((self.height, self.width, components), storage)

    size = property(lambda self: self._size)
    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    components = property(lambda self: self._components)
    samples = property(lambda self: self._samples)
    dtype = property(lambda self: self._dtype)
    depth = property(lambda self: self._depth)

    @property
    def render_target(self):
        """Its format as the fragment loop writes it (a colour renderbuffer's)."""
        return RenderTarget(self._dtype, self._components)

    def release(self):
        pass
