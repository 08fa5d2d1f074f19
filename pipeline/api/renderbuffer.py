"""moderngl.Renderbuffer: colour storage of any of moderngl's formats (1 to 4 components of a dtype), or Z24
depth storage; multisampled, four samples per pixel."""
import numpy as np

from ..fragment.render_targets import RenderTarget
from ..raster.multisample import SAMPLES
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
        stored = stored_samples(samples)
        self.ctx = ctx
        self.extra = None
        self._size = (int(width), int(height))
        self._samples = samples
        self._depth = depth
        if depth:
            self._components, self._dtype = 1, "f4"
            self.array = np.zeros((self.height, self.width) + stored, np.uint32)
        else:
            check_components(components, "renderbuffer")
            self._components, self._dtype = components, dtype
            storage = texel_formats.texel_format(dtype, "renderbuffer").storage
            self.array = np.zeros((self.height, self.width) + stored + (components,), storage)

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


def stored_samples(samples):
    """The sample axis of a multisampled image's array: () for samples=0, else (4,): llvmpipe makes samples 1, 2
    and 4 all 4x (Mesa asks for 1 as 2, then the smallest count supported; notes/llvmpipe-msaa.md section 1), while
    moderngl's `samples` reports the count asked for. moderngl refuses any other count before GL sees it."""
    if isinstance(samples, bool) or samples not in (0, 1, 2, 4):
        raise Error("the number of samples is invalid")       # moderngl's (ctx.max_samples is 4)
    return (SAMPLES,) if samples else ()
