"""The framebuffer's pixel formats and their conversions, as llvmpipe and Mesa's util_format do them:
RGBA8 (UNORM8, packed little-endian in a uint32, R in the low byte) and Z24 (24-bit unsigned-normalized
depth in a uint32): the shader's values as written, clear values, and read-back."""
import sys

import numpy as np

from ..kernels.jit import kernel

assert sys.byteorder == "little", "the colour buffer is written as packed little-endian RGBA"

DEPTH_MAX = 0xFFFFFF
_DEPTH_MAX_F = np.float32(DEPTH_MAX)
_255 = np.float32(255.0)
_ZERO = np.float32(0.0)
_ONE = np.float32(1.0)


@kernel
def to_unorm8(c):
    """lp_bld_conv.c: round_half_even(float32(c * 255)), saturated to [0, 255]; NaN gives 0. No clamp before
    the multiply."""
    v = c * _255
    v = v if v > _ZERO else _ZERO  # also NaN -> 0
    v = v if v < _255 else _255
    return np.uint32(np.rint(v))


@kernel
def pack_unorm8(color):
    """A vec4 colour as packed RGBA8."""
    return (to_unorm8(color.x) | (to_unorm8(color.y) << np.uint32(8)) | (to_unorm8(color.z) << np.uint32(16))
            | (to_unorm8(color.w) << np.uint32(24)))


def clear_unorm8(value):
    """A clear colour component as Mesa packs it (util_format float_to_ubyte): exact round-to-nearest of f*255."""
    f = np.float32(value)
    if not f > 0:
        return 0
    if f >= 1:
        return 255
    magic = np.float32(f * np.float32(255.0 / 256.0)) + np.float32(32768.0)
    return int(np.array(magic, np.float32).view(np.uint32) & 0xFF)


def clear_rgba8(red, green, blue, alpha):
    """The packed RGBA8 value glClear writes."""
    return np.array([clear_unorm8(v) for v in (red, green, blue, alpha)], np.uint8).view(np.uint32)[0]


@kernel
def to_z24(z, low, high):
    """lp_bld_depth.c: z clamped to [0, 1], then to the depth clamp's [low, high] ([0, 1] without it;
    lp_state_fs.c lp_build_depth_clamp), then round_half_even(float32(z * 0xffffff)). Each clamp is
    lp_build_clamp, min then max, as x86 minps/maxps: a NaN z becomes 1 (minps returns its second operand
    when the first is NaN)."""
    if not z < _ONE:
        z = _ONE
    if z < _ZERO:
        z = _ZERO
    if not z < high:
        z = high
    if z < low:
        z = low
    return np.uint32(np.rint(z * _DEPTH_MAX_F))


def clear_z24(depth: float) -> int:
    """glClear's depth: moderngl passes a float32; util_pack_z gives z >= 1 ? 0xffffff : lrint(z * 0xffffff)
    in double."""
    z = float(np.float32(depth))
    return DEPTH_MAX if z >= 1.0 else int(np.rint(max(z, 0.0) * DEPTH_MAX))


def quad_clear_z24(depth: float) -> int:
    """A scissored glClear's depth, as the quad Mesa draws for it stores it: the float32 depth as clip z
    (2 z - 1), through the viewport transform (z * 0.5 + 0.5, fused as the draw JIT's), then to_z24 (measured:
    4,007 depths, none different; clear_z24 differs on 381)."""
    half = np.float32(0.5)
    clip_z = np.float32(depth) * np.float32(2.0) - np.float32(1.0)
    window_z = np.float32(np.float64(clip_z) * np.float64(half) + np.float64(half))
    return int(to_z24(window_z, _ZERO, _ONE))


def z24_to_float(z24):
    """Depth read back as float: (float)(z * (1.0 / 0xffffff)) in double (u_format_zs.c)."""
    return (z24.astype(np.float64) * (1.0 / DEPTH_MAX)).astype(np.float32)
