"""32-bit int arithmetic and bit patterns: an integer hash of the pixel (multiplications that wrap, xor,
shifts both ways, shift counts of 32 and more, which use their low 5 bits, `~`, `&`, `|`), the bits of a
float (floatBitsToInt) and a float made from bits (intBitsToFloat), isnan and isinf, int // and % with
negative operands, and abs, sign, min, max and clamp on ints. Each output byte is a whole number over
255, so every bit of the ints shows. One Python source: OpenGL draws its translation."""
from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import draw_full_screen, framebuffer

SIZE = (64, 48)
MANTISSA = 0x007FFFFF
ONE_BITS = 0x3F800000


def vertex(in_pos: vec2) -> {"v_uv": vec2}:
    return vec4(in_pos, 0.0, 1.0), in_pos * 0.5 + 0.5


def scramble(h: int) -> int:
    h ^= h >> 13
    h *= 1274126177
    h = h ^ (h << 7) ^ (h >> 16)
    return h


def fragment(v_uv: vec2, gl_FragCoord: vec4) -> vec4:
    x, y = int(gl_FragCoord.x), int(gl_FragCoord.y)
    h = scramble(x * 73856093 ^ y * 19349663)
    wide = (h << (x % 40)) | (~h & (y - 24) >> (y % 37))
    bits = floatBitsToInt(v_uv.x * 3.7 - 1.2)
    unit = intBitsToFloat(h & MANTISSA | ONE_BITS) - 1.0
    odd = sqrt(v_uv.x - 0.5)
    steep = 1.0 / (v_uv.y - 0.5)
    flags = (1 if isnan(odd) else 0) + (2 if isinf(steep * steep * steep * 1e30) else 0)
    mixed = (x - 32) // (y % 5 - 2) + (bits >> 9) % (y - 20)
    mixed += clamp(abs(x - 32) * sign(y - 24), -20, 20) + min(x, y) - max(x, 7)
    r = float(h & 255) / 255.0
    g = float((wide >> 8) & 255) / 255.0
    b = float((bits >> (y % 24)) & 255) / 255.0
    return vec4(r, g, b * 0.5 + unit * 0.5, float((mixed & 63) * 4 + flags) / 255.0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    prog = program_pair(ctx, python=(vertex, fragment))
    draw_full_screen(ctx, prog)
    return fbo
