"""Texel formats: moderngl's texture dtypes, how GL stores each, and what the samplers read.

A texture keeps its texels as GL does, one NumPy array per mipmap level (height, width, components) of the
dtype's storage type. The sampling functions read a copy of every level in one flat array with four
channels per texel, in one of three types chosen by the sampler (sampling.binding): float32 for the
sampler2D formats (an 'f1' texel as its byte value, 0.0 to 255.0, which the 8-bit path reads as it is and
the float path converts as llvmpipe does), int32 for isampler2D and uint32 for usampler2D."""
from dataclasses import dataclass

import numpy as np

UNORM8, FLOAT, INT, UINT, DEPTH24 = range(5)  # how a format's values reach a shader (texture state FORMAT)
# an 8-bit value as a shader reads it: float(x) * (float)(1.0 / 255), one rounding (lp_bld_conv.c,
# lp_build_unsigned_norm_to_float; 126 of the 256 values differ from a correctly rounded x / 255)
UNORM8_SCALE = np.float32(1.0 / 255.0)
# a depth texture's Z24 value as a shader reads it: float(z) * float32(1 / 16777215) (0x33800001), the same
# function's 24-bit case (notes/llvmpipe-sampling-cube-array-3d-shadow.md section 2.1)
Z24_SCALE = np.float32(1.0 / 16777215.0)
Z24_MAX = 16777215


@dataclass(frozen=True)
class TexelFormat:
    dtype: str                  # moderngl's name
    storage: type               # one component as GL stores it
    kind: int                   # UNORM8, FLOAT, INT or UINT
    gl_names: tuple             # GL's internal format for 1 to 4 components

    @property
    def sampler(self):
        """The GLSL sampler type that reads this format."""
        return {INT: "isampler2D", UINT: "usampler2D"}.get(self.kind, "sampler2D")

    @property
    def sampled_type(self):
        """The type of the flat copy the sampling functions read."""
        return {INT: np.int32, UINT: np.uint32}.get(self.kind, np.float32)


def _names(prefix, suffix):
    return tuple(f"GL_{channels}{prefix}{suffix}" for channels in ("R", "RG", "RGB", "RGBA"))


FORMATS = {
    "f1": TexelFormat("f1", np.uint8, UNORM8, _names("8", "")),
    "f2": TexelFormat("f2", np.float16, FLOAT, _names("16", "F")),
    "f4": TexelFormat("f4", np.float32, FLOAT, _names("32", "F")),
    "u1": TexelFormat("u1", np.uint8, UINT, _names("8", "UI")),
    "u2": TexelFormat("u2", np.uint16, UINT, _names("16", "UI")),
    "u4": TexelFormat("u4", np.uint32, UINT, _names("32", "UI")),
    "i1": TexelFormat("i1", np.int8, INT, _names("8", "I")),
    "i2": TexelFormat("i2", np.int16, INT, _names("16", "I")),
    "i4": TexelFormat("i4", np.int32, INT, _names("32", "I")),
}
# ctx.depth_texture's: GL_DEPTH_COMPONENT24, held as Z24 values (uint32), one component
DEPTH_FORMAT = TexelFormat("f4", np.uint32, DEPTH24, ("GL_DEPTH_COMPONENT24",) * 4)


def texel_format(dtype, what):
    """The format of a moderngl dtype name, or an error naming `what` asked for it."""
    from ..api.errors import Error
    found = FORMATS.get(dtype)
    if found is None:
        raise Error(f"{what}: dtype {dtype!r} is not supported (use one of {', '.join(FORMATS)})")
    return found


def sampled_copy(levels, texel_format):
    """Every level's texels, one after another, four channels each (the missing ones 0: the texture's
    swizzle never reads them), as the sampling functions read them; and each level's offset in it. A level is
    (height, width, components) in 2D, (images, height, width, components) for the other targets; a depth
    texture's Z24 values are read as float(z) * Z24_SCALE."""
    levels = [level if level.ndim == 4 else level[None] for level in levels]
    offsets, total = [], 0
    for level in levels:
        offsets.append(total)
        total += level.shape[0] * level.shape[1] * level.shape[2] * 4
    flat = np.zeros(max(total, 4), texel_format.sampled_type)
    for level, offset in zip(levels, offsets):
        images, height, width, components = level.shape
        view = flat[offset:offset + images * height * width * 4].reshape(images, height, width, 4)
        if texel_format.kind == DEPTH24:
            view[..., 0] = level[..., 0].astype(np.float32) * Z24_SCALE
        else:
            view[..., :components] = level      # a uint's and an int's value, a half's float, a byte's value
    return flat, offsets
