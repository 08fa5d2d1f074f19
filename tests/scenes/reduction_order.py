"""Sums of many terms, grouped as Mesa's GLSL compiler groups them (opt_rebalance_tree.cpp: a chain of one
operator of four terms or more becomes a balanced tree), which rounds differently from left to right.

Two perspective triangles carry 16 smooth float varyings; the fragment shader outputs fract(sum * 65536)
of the first 4, 5, 9 and 15 of them: the power-of-two scale is exact and moves a one-ulp difference of a
sum into the high bits of its channel, so any difference of grouping shows on most pixels.
"""
import numpy as np

from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)
NAMES = [f"v{k}" for k in range(16)]


def vertex(in_pos: vec4, in_a: vec4, in_b: vec4, in_c: vec4, in_d: vec4) -> {name: float for name in NAMES}:
    return (in_pos, in_a.x, in_a.y, in_a.z, in_a.w, in_b.x, in_b.y, in_b.z, in_b.w,
            in_c.x, in_c.y, in_c.z, in_c.w, in_d.x, in_d.y, in_d.z, in_d.w)


def fragment(v0: float, v1: float, v2: float, v3: float, v4: float, v5: float, v6: float, v7: float,
             v8: float, v9: float, v10: float, v11: float, v12: float, v13: float, v14: float, v15: float) -> vec4:
    s4 = v0 + v1 + v2 + v3
    s5 = v0 + v1 + v2 + v3 + v4
    s9 = v0 + v1 + v2 + v3 + v4 + v5 + v6 + v7 + v8
    s15 = v0 + v1 + v2 + v3 + v4 + v5 + v6 + v7 + v8 + v9 + v10 + v11 + v12 + v13 + v14
    return vec4(fract(s4 * 65536.0), fract(s5 * 65536.0), fract(s9 * 65536.0), fract(s15 * 65536.0))


VERTEX_GLSL = ("#version 330\nin vec4 in_pos;\nin vec4 in_a;\nin vec4 in_b;\nin vec4 in_c;\nin vec4 in_d;\n"
               + "".join(f"out float {name};\n" for name in NAMES) + "void main() {\n    gl_Position = in_pos;\n"
               + "".join(f"    {name} = in_{'abcd'[k // 4]}.{'xyzw'[k % 4]};\n" for k, name in enumerate(NAMES))
               + "}\n")
FRAGMENT_GLSL = ("#version 330\n" + "".join(f"in float {name};\n" for name in NAMES) + "out vec4 f_color;\n"
                 "void main() {\n"
                 + "".join(f"    float s{n} = {' + '.join(NAMES[:n])};\n" for n in (4, 5, 9, 15))
                 + "    f_color = vec4(fract(s4 * 65536.0), fract(s5 * 65536.0), fract(s9 * 65536.0), "
                   "fract(s15 * 65536.0));\n}\n")


def render(ctx):
    prog = program_pair(ctx, python=(vertex, fragment), glsl=(VERTEX_GLSL, FRAGMENT_GLSL))
    rng = np.random.default_rng(12)
    positions = np.array([[-0.9, -0.9, 0.0, 1.0], [1.8, -1.6, 0.5, 2.0], [-0.3, 0.9, 0.2, 1.0],
                          [0.9, 0.9, 0.1, 1.0], [-0.9, 0.2, 0.3, 1.0], [0.6, -0.9, 0.0, 1.5]], "f4")
    values = rng.uniform(0.0, 1.0, (6, 16)).astype("f4")
    vbo = ctx.buffer(np.concatenate([positions, values], axis=1).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "4f 4f 4f 4f 4f", "in_pos", "in_a", "in_b", "in_c", "in_d")])
    fbo = framebuffer(ctx, SIZE)
    vao.render()
    return fbo
