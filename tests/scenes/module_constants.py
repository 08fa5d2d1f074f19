"""Constants of the shader's module: a float that float32 cannot hold exactly (0.1, read as GLSL reads it: as a
float32, not as Python's float64), and arrays, one of floats written as a plain tuple and one of vec2s made with
array(vec2, 3), indexed by a loop variable and by a computed index. One Python source: OpenGL draws its
translation, where each constant is written out."""
from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import draw_full_screen, framebuffer

SIZE = (64, 48)
TENTH = 0.1
WEIGHTS = (0.1, 0.2, 0.7)
OFFSETS = array(vec2, 3)(vec2(0.3, -0.2), vec2(-0.45, 0.1), vec2(0.05, 0.6))
STEPS = (3, 5, 7)


def vertex(in_pos: vec2) -> {"v_uv": vec2}:
    return vec4(in_pos, 0.0, 1.0), in_pos * 0.5 + 0.5


def fragment(v_uv: vec2, gl_FragCoord: vec4) -> vec4:
    total = vec2(0.0)
    for i in range(3):
        total += (v_uv + OFFSETS[i]) * WEIGHTS[i]
    pick = STEPS[int(gl_FragCoord.x) % 3]
    bits = floatBitsToInt(v_uv.x + v_uv.y * TENTH)                 # every bit of a float32 sum
    return vec4(fract(total * 37.0), float((bits ^ bits >> 8) & 255) / 255.0, float(pick) / 8.0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    prog = program_pair(ctx, python=(vertex, fragment))
    draw_full_screen(ctx, prog)
    return fbo
