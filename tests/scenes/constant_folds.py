"""Mesa's rewrites where the constants are module constants and locals assigned once (Mesa propagates them
before it rewrites): pow by a module constant 2.0, mix with a constant t from the module and from a local,
x times a module constant 1.0, exp2(log2(x) * 2.0) through a module constant. The low byte of each result's
bits is output, so a rounding difference shows. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)
GAMMA = 2.0
ONE = 1.0
BLEND = 0.3
GREY = vec3(0.5)


def vertex(in_pos: vec2, in_color: vec3) -> {"v_color": vec3, "v_uv": vec2}:
    return vec4(in_pos, 0.0, 1.0), in_color, in_pos * 0.5 + 0.5


def low_byte(x: float) -> float:
    bits = floatBitsToInt(x)
    return float((bits ^ bits >> 8) & 255) / 255.0


def fragment(v_color: vec3, v_uv: vec2) -> vec4:
    k = 0.25
    shade = mix(v_color, GREY, BLEND)
    red = pow(v_uv.x * 3.0 + 0.1, GAMMA) + v_color.x * ONE
    green = mix(v_color.y, v_uv.y, k) + shade.z
    blue = exp2(log2(v_uv.y + 0.5) * GAMMA) + mix(v_color.z, 1.0, v_uv.x)
    return vec4(low_byte(red), low_byte(green), low_byte(blue), low_byte(shade.x + shade.y))


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, 0.9, 0.1, 0.3), (1, -1, 0.2, 0.8, 0.6), (1, 1, 0.4, 0.35, 0.95),
                     (-1, -1, 0.9, 0.1, 0.3), (1, 1, 0.4, 0.35, 0.95), (-1, 1, 0.05, 0.6, 0.15)], "f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_color")]).render()
    return fbo
