"""One Python source, no GLSL: OpenGL draws the shaders' translation (pipeline.glsl_source).

The shaders use every construct the translator handles: helpers (one called with a float and with a
vec3, so GLSL gets two overloads; one calling another; one returning nothing useful but a value per path),
for loops counting up and down with a step, while with break and continue, if / elif / else, conditional
expressions, `and` / `or` / `not`, an int next to a float (converted, as GLSL does), tuple assignment,
annotated and augmented assignment, int // and % with negative operands and zero divisors, module constants (a float, an int, a vec3, math.pi), locals whose names
GLSL reserves (`input`, `filter`, `gl_Position`), a local named after an output, print (emulator only) and
discard in the middle of the shader. A 96x64 quad of four coloured corners, one varying of each
interpolation qualifier.
"""
import math

import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 64)
BACKGROUND = (0, 0, 0, 0)
RINGS = 3
TINT = vec3(0.9, 0.6, 0.3)
GAIN = 0.75


def vertex(in_pos: vec2, in_color: vec3, gl_VertexID: int) -> {"v_color": vec3, "v_uv": noperspective(vec2),
                                                                "v_id": flat(float)}:
    gl_Position = vec4(in_pos, 0.0, 1.0)
    v_uv = in_pos * 0.5 + 0.5
    return gl_Position, in_color, v_uv, gl_VertexID * 0.25


def squash(x):
    return x * x * (3.0 - 2.0 * x)


def band(t: float, count: int) -> float:
    total = 0.0
    for k in range(count):
        if k == 1:
            continue
        total += squash(fract(t * (k + 2)))
    return total / count


def pick(c: vec3, which: int) -> float:
    if which == 0:
        return c.x
    elif which == 1:
        return c.y
    return c.z


def fragment(v_color: vec3, v_uv: vec2, v_id: float, gl_FragCoord: vec4) -> vec4:
    input = squash(v_color)
    filter: float = band(v_uv.x, RINGS)
    steps = 0
    acc = 0.0
    while acc < 1.0:
        steps += 1
        acc += v_uv.y * 0.5 + 0.1
        if steps > 6:
            break
    down = 0.0
    for j in range(9, 0, -3):
        down += fract(v_uv.x * j)
    a, b = v_uv.x, v_uv.y
    a, b = b, a
    if gl_FragCoord.x > 40.0 and gl_FragCoord.x < 44.0:
        discard()
    shade = pick(input, int(v_id) - 3 * (int(v_id) // 3)) if not (a > 0.9 or b > 0.95) else GAIN
    print(shade)
    ring = math.pi * 0.25 * steps / 7
    column, row = int(gl_FragCoord.x) - 48, int(gl_FragCoord.y)
    quotient = column // (row % 7 - 3)          # GLSL's int division: toward zero, and by zero
    remainder = column % (row % 5 - 2)          # llvmpipe's: of the unsigned bit patterns
    remainder //= 3
    gl_Position = vec3(filter, down / 3.0, ring) + 0.01 * vec3(quotient, remainder % 61, 0.0)
    return vec4(mix(TINT, gl_Position, shade), 1.0 if a < b else 0.5)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-0.95, -0.9, 1, 0, 0), (0.9, -0.95, 0, 1, 0), (0.95, 0.9, 0, 0, 1),
                     (-0.95, -0.9, 1, 0, 0), (0.95, 0.9, 0, 0, 1), (-0.9, 0.95, 1, 1, 0)], dtype="f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    vbo = ctx.buffer(rows.tobytes())
    ctx.vertex_array(prog, [(vbo, "2f 3f", "in_pos", "in_color")]).render()
    return fbo
