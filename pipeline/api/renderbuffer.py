"""moderngl.Renderbuffer: RGBA8 colour or Z24 depth storage."""
import numpy as np

from .errors import Error
from .strict import StrictAttributes


class Renderbuffer(StrictAttributes):
    _PUBLIC = ("ctx", "size", "width", "height", "components", "samples", "dtype", "depth", "array", "packed",
               "extra")

    def __init__(self, ctx, size, components=4, samples=0, dtype="f1", depth=False):
        width, height = size
        if width < 0 or height < 0:
            raise Error(f"renderbuffer: size must not be negative, got {size}")
        if samples not in (0, 1):
            raise Error("renderbuffer: multisampling is not supported yet")
        if not depth and (dtype != "f1" or components != 4):
            raise Error("renderbuffer: only 4-component 'f1' (RGBA8) colour renderbuffers are supported")
        self.ctx = ctx
        self.extra = None
        self.size = (int(width), int(height))
        self.width, self.height = self.size
        self.components = 1 if depth else components
        self.samples = samples
        self.dtype = dtype
        self.depth = depth
        if depth:
            self.array = np.zeros((self.height, self.width), np.uint32)
        else:
            self.array = np.zeros((self.height, self.width, 4), np.uint8)
            self.packed = self.array.view(np.uint32).reshape(self.height, self.width)  # RGBA8 as uint32

    def release(self):
        pass
