"""Denormals flushed to zero, as llvmpipe draws (kernels/denormals.py): in the vertex shader (a denormal
uniform doubled, a product too small for a normal float) and in the fragment shader (varyings scaled down
through the denormal range, sums with a denormal uniform, a quotient that underflows). The low bytes of each
result's bits show whether it was flushed. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import draw_full_screen, framebuffer

SIZE = (64, 32)


def vertex(in_pos: vec2, *, u_tiny: float, u_small: float) -> {"v_bits": flat(ivec2), "v_uv": vec2}:
    return (vec4(in_pos, 0.0, 1.0), ivec2(floatBitsToInt(u_tiny * 2.0), floatBitsToInt(u_small * (in_pos.x * 1e-9))),
            in_pos * 0.5 + 0.5)


def low_bytes(x: float) -> float:
    bits = floatBitsToInt(x)
    return float((bits ^ bits >> 8 ^ bits >> 16) & 255)


def fragment(v_bits: ivec2, v_uv: vec2, *, u_tiny: float, u_small: float) -> vec4:
    scaled = v_uv.x * 1.5e-37
    halved = scaled * 0.5
    summed = scaled * v_uv.y + u_tiny
    quotient = u_small / (v_uv.y * 1e9 + 1.0)
    mixed = mix(scaled, u_tiny, v_uv.y)
    return vec4(low_bytes(halved) + low_bytes(summed), low_bytes(quotient) + low_bytes(mixed),
                float((v_bits.x ^ v_bits.y) & 255), 255.0) / 510.0


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=False)
    prog = program_pair(ctx, python=(vertex, fragment))
    prog["u_tiny"].value = float(np.float32(3e-39))
    prog["u_small"].value = float(np.float32(2e-30))
    draw_full_screen(ctx, prog)
    return fbo
