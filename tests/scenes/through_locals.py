"""Mesa's rewrites through local variables, which NIR sees as the values they hold: a lit colour summed as
diffuse + specular + ambient from locals (NIR adds the ambient term to the first product), sqrt(a) * sqrt(a)
and exp2(log2(a) * 2.0) over locals, and a common factor of two locals' products. The low byte of each
result's bits is output, so a rounding difference shows. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec2, in_color: vec3) -> {"v_color": vec3, "v_uv": vec2}:
    return vec4(in_pos, 0.0, 1.0), in_color, in_pos * 0.5 + 0.5


def low_byte(x: float) -> float:
    bits = floatBitsToInt(x)
    return float((bits ^ bits >> 8) & 255) / 255.0


def fragment(v_color: vec3, v_uv: vec2) -> vec4:
    diffuse = v_color.x * v_uv.y
    specular = v_color.y * v_uv.x
    ambient = v_color.z * 0.5 + 0.1
    lit = diffuse + specular + ambient
    root = sqrt(v_uv.x + 0.25)
    level = log2(v_uv.y + 0.5)
    first = v_uv.x * v_color.y
    second = v_uv.x * v_color.z
    return vec4(low_byte(lit), low_byte(root * root), low_byte(exp2(level * 2.0)), low_byte(first + second))


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, 0.9, 0.1, 0.3), (1, -1, 0.2, 0.8, 0.6), (1, 1, 0.4, 0.35, 0.95),
                     (-1, -1, 0.9, 0.1, 0.3), (1, 1, 0.4, 0.35, 0.95), (-1, 1, 0.05, 0.6, 0.15)], "f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_color")]).render()
    return fbo
