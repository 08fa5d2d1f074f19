"""The colour attachments' formats, and how the output merger writes a fragment's colour into each, as
llvmpipe does (notes/llvmpipe-render-targets.md sections 1-4, no mismatch): every moderngl dtype with 1 to 4
components. Each attachment is written by its own format; a channel the colour mask leaves off keeps its
bits; an output's extra components are dropped (the shader pads a short one with zeros, alpha too).

- 'f1' (UNORM8): pixel_formats.to_unorm8 per channel. RGBA8 is stored packed in a uint32 and blends in 8-bit
  arithmetic (blending.py); the 1-3 component forms are bytes.
- 'f4': the float32 bits as they are; blending in float32 (float_blending.py).
- 'f2': each float32 narrowed to half rounding toward zero (vcvtps2ph, imm 3; lp_bld_conv.c:183), kept as
  its bits (uint16); blending in float32 on the stored halves widened, with denormals kept (llvmpipe clears
  DAZ and FTZ around it, lp_state_fs.c:2458-2461), the result narrowed as above.
- integer dtypes: the output's bits saturated to the format's range (lp_bld_conv.c:816-846); 32-bit ones
  stored as they are. GL ignores blending for them.

A format without alpha (1-3 components) blends by alphaless_blending.py's rules.

A format is part of the fragment loop's key (state.py's rule): `write_source` gives the statement the loop
generator writes for it, so each layout of attachments has its own loop."""
from dataclasses import dataclass

import numpy as np
from numba.extending import register_jitable

from ..kernels.denormals import keep_denormals, restore_fp_state
from ..kernels.jit import kernel
from ..sampling import texel_formats
from ..shading.integer import floatBitsToInt, intBitsToFloat
from . import alphaless_blending
from .float_blending import blended_channel
from .pixel_formats import pack_unorm8, to_unorm8

_INTEGER_RANGES = {"u1": (0, 255), "u2": (0, 65535), "i1": (-128, 127), "i2": (-32768, 32767)}


@dataclass(frozen=True)
class RenderTarget:
    """A colour attachment's format as the fragment loop writes it."""
    dtype: str          # moderngl's: f1 f2 f4 u1 u2 u4 i1 i2 i4
    components: int     # 1 to 4

    @property
    def texel_format(self):
        return texel_formats.FORMATS[self.dtype]

    @property
    def packed(self):
        """RGBA8, written as one uint32 per pixel."""
        return self.dtype == "f1" and self.components == 4

    @property
    def output_kind(self):
        """The component type of the shader output that may be written to it (GLSL 3.30 section 4.3.6)."""
        return {texel_formats.INT: "int", texel_formats.UINT: "uint"}.get(self.texel_format.kind, "float")


    @property
    def kernel_array(self):
        """(dtype, ndim) of the array the loop writes."""
        if self.packed:
            return np.uint32, 2
        return (np.uint16 if self.dtype == "f2" else self.texel_format.storage), 3

    def channel_view(self, pixels):
        """An attachment's (height, width, components) storage as the stored channel values: a half's bits."""
        return pixels.view(np.uint16) if self.dtype == "f2" else pixels

    def kernel_view(self, pixels):
        """The array the loop writes, over an attachment's (height, width, components) storage; a 4x one's
        (height, width, 4, components) with the samples side by side (raster/multisample.py)."""
        if pixels.ndim == 4:
            pixels = pixels.reshape(pixels.shape[0], -1, pixels.shape[3])
        if self.packed:
            return pixels.view(np.uint32).reshape(pixels.shape[:2])
        return self.channel_view(pixels)

    def write_source(self, target, y, x, colour, mask):
        """The loop's statement writing `colour` (a vec4, ivec4 or uvec4 expression) at (y, x)."""
        if self.packed:
            return (f"old = {target}[{y}, {x}]; {target}[{y}, {x}] = merge(old, blended(old, pack_unorm8({colour}), "
                    f"blending, rgba8_blend), {mask})")
        if self.dtype == "f1":
            return f"write_unorm8({target}, {y}, {x}, {colour}, {mask}, blending, blend_state)"
        if self.dtype == "f4":
            return f"write_float({target}, {y}, {x}, {colour}, {mask}, blending, blend_state)"
        if self.dtype == "f2":
            return f"write_half({target}, {y}, {x}, {colour}, {mask}, blending, blend_state)"
        if self.dtype in _INTEGER_RANGES:
            low, high = _INTEGER_RANGES[self.dtype]
            return f"write_saturated({target}, {y}, {x}, {colour}, {mask}, {low}, {high})"
        return f"write_bits({target}, {y}, {x}, {colour}, {mask})"

    def __str__(self):
        return f"{self.components}-component {self.dtype!r} ({self.texel_format.gl_names[self.components - 1]})"


RGBA8 = RenderTarget("f1", 4)


@register_jitable(inline="always")
def _channels(colour):
    return colour.x, colour.y, colour.z, colour.w


@register_jitable(inline="always")
def _on(mask, channel):
    return (mask >> np.uint32(8 * channel)) & np.uint32(0xFF) != np.uint32(0)


@register_jitable
def write_unorm8(target, y, x, colour, mask, blending, blend_state):
    """1-3 component UNORM8 (RGBA8 is written packed)."""
    values = _channels(colour)
    n_channels = target.shape[2]
    if blending:                                   # bytes in, bytes out: the stored ones, alpha 255
        source = pack_unorm8(colour)
        stored = np.uint32(0xFF000000)
        for c in range(n_channels):
            stored |= np.uint32(target[y, x, c]) << np.uint32(8 * c)
        for c in range(n_channels):
            if _on(mask, c):
                target[y, x, c] = np.uint8(alphaless_blending.unorm8_channel(c, source, stored, n_channels,
                                                                             blend_state))
        return
    for c in range(n_channels):
        if _on(mask, c):
            target[y, x, c] = np.uint8(to_unorm8(values[c]))


@register_jitable
def write_float(target, y, x, colour, mask, blending, blend_state):
    values = _channels(colour)
    n_channels = target.shape[2]
    if blending and n_channels == 4:
        old = (target[y, x, 0], target[y, x, 1], target[y, x, 2], target[y, x, 3])
        for c in range(4):
            if _on(mask, c):
                target[y, x, c] = blended_channel(c, values[c], old[c], values[3], old[3], blend_state)
        return
    for c in range(n_channels):
        if _on(mask, c):
            target[y, x, c] = alphaless_blending.float_channel(c, values[c], target[y, x, c], values[3], n_channels,
                                                               blend_state) if blending else values[c]


@register_jitable
def half_bits(value):
    """float32 to half, rounding toward zero (vcvtps2ph imm 3): finite values beyond 65504 give 65504, an
    infinity stays one, a NaN keeps its sign and top payload bits with the quiet bit set; halves' subnormals
    are produced (llvmpipe turns DAZ/FTZ off around the store), float32 denormals give zero."""
    bits = np.uint32(floatBitsToInt(value) & 0xFFFFFFFF)
    sign = (bits >> np.uint32(16)) & np.uint32(0x8000)
    exponent = np.int64((bits >> np.uint32(23)) & np.uint32(0xFF))
    mantissa = bits & np.uint32(0x7FFFFF)
    if exponent == 255:
        if mantissa == 0:
            return np.uint16(sign | np.uint32(0x7C00))
        return np.uint16(sign | np.uint32(0x7E00) | (mantissa >> np.uint32(13)))
    half_exponent = exponent - 127 + 15
    if half_exponent >= 31:
        return np.uint16(sign | np.uint32(0x7BFF))              # 65504
    if half_exponent <= 0:                                     # a half subnormal, or zero: truncate
        if exponent == 0 or half_exponent < -10:
            return np.uint16(sign)
        significand = mantissa | np.uint32(0x800000)
        return np.uint16(sign | (significand >> np.uint32(14 - half_exponent)))
    return np.uint16(sign | np.uint32(half_exponent << 10) | (mantissa >> np.uint32(13)))


@register_jitable
def half_value(bits):
    """The float32 of a half's bits, exactly (vcvtph2ps)."""
    bits = np.uint32(bits)
    sign = (bits & np.uint32(0x8000)) << np.uint32(16)
    exponent = (bits >> np.uint32(10)) & np.uint32(0x1F)
    mantissa = bits & np.uint32(0x3FF)
    if exponent == 0:                             # zero or subnormal: mantissa * 2^-24, a normal float32
        magnitude = np.float32(mantissa) * np.float32(2.0 ** -24)
        return -magnitude if sign else magnitude
    if exponent == 31:
        return intBitsToFloat(np.int64(sign | np.uint32(0x7F800000) | (mantissa << np.uint32(13))))
    return intBitsToFloat(np.int64(sign | ((exponent + np.uint32(112)) << np.uint32(23)) | (mantissa << np.uint32(13))))


@register_jitable
def write_half(target, y, x, colour, mask, blending, blend_state):
    values = _channels(colour)
    n_channels = target.shape[2]
    if blending:
        fp_state = keep_denormals()
        d_alpha = half_value(target[y, x, 3]) if n_channels == 4 else np.float32(1.0)
        for c in range(n_channels):
            if _on(mask, c):
                d = d_alpha if c == 3 else half_value(target[y, x, c])
                result = blended_channel(c, values[c], d, values[3], d_alpha, blend_state) if n_channels == 4 else \
                    alphaless_blending.float_channel(c, values[c], d, values[3], n_channels, blend_state)
                target[y, x, c] = half_bits(result)
        restore_fp_state(fp_state)
        return
    for c in range(n_channels):
        if _on(mask, c):
            target[y, x, c] = half_bits(values[c])


@register_jitable
def write_saturated(target, y, x, colour, mask, low, high):
    values = _channels(colour)
    for c in range(target.shape[2]):
        if _on(mask, c):
            target[y, x, c] = min(max(np.int64(values[c]), low), high)


@register_jitable
def write_bits(target, y, x, colour, mask):
    values = _channels(colour)
    for c in range(target.shape[2]):
        if _on(mask, c):
            target[y, x, c] = values[c]


@kernel
def halves_of(values):
    """half_bits of every float32 of an array (glClear and blits store halves as a draw does)."""
    flat = values.ravel()
    out = np.empty(flat.size, np.uint16)
    for i in range(flat.size):
        out[i] = half_bits(flat[i])
    return out.reshape(values.shape)
