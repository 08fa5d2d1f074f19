"""Perspective-correct interpolation on a floor receding to the horizon.

A 128x96 view over a huge floor quad (two triangles, from 0.3 to 400 units in
front of the camera, w spanning three orders of magnitude). Its texture
coordinate `v_uv` runs 0..240 across it and 0..800 along it (half-unit squares), and the fragment shader turns it into
a checkerboard with a colour gradient inside each square:

    colour = (fract(u), fract(v), checker(u, v))

so any error in the perspective divide (the per-pixel 1/w reciprocal, the
plane equations of v*w and 1/w) moves a square's edge or changes a gradient
byte. A second, subdivided wall (the library `color` shader) recedes along
the right side, to test the same with many small triangles.
"""
import moderngl
import numpy as np

from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.tools.scene import program_pair
from pipeline.transforms import column_major, perspective

from _scene_helpers import UV_VERT, color_program, draw_coloured, framebuffer, uv_vertex

SIZE = (128, 96)
BACKGROUND = (0, 0, 0, 0)


def checker_fragment(v_uv: vec2) -> vec4:
    cell = floor(v_uv)
    check = mod(cell.x + cell.y, 2.0)
    return vec4(fract(v_uv.x), fract(v_uv.y), 0.25 + 0.75 * check, 1.0)


CHECKER_FRAG = """
#version 330
in vec2 v_uv;
out vec4 f_color;
void main() {
    vec2 cell = floor(v_uv);
    float check = mod(cell.x + cell.y, 2.0);
    f_color = vec4(fract(v_uv.x), fract(v_uv.y), 0.25 + 0.75 * check, 1.0);
}
"""


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
    # camera at the origin looking down -z, 1 unit above the floor y = -1, slightly turned
    c, s = np.cos(np.radians(12)), np.sin(np.radians(12))
    view = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])
    mvp = perspective(60.0, SIZE[0] / SIZE[1], 0.1, 500.0) @ view

    # the floor: x in [-60, 60], z in [-400, -0.3], uv (0..240, 0..800)
    floor_data = np.array([
        (-60, -1, -0.3, 0, 0), (60, -1, -0.3, 240, 0), (60, -1, -400, 240, 800), (-60, -1, -400, 0, 800),
    ], dtype="f4")
    prog = program_pair(ctx, python=(uv_vertex, checker_fragment), glsl=(UV_VERT, CHECKER_FRAG))
    prog["mvp"].write(column_major(mvp))
    vbo = ctx.buffer(floor_data.tobytes())
    ibo = ctx.buffer(np.array([0, 1, 2, 0, 2, 3], dtype="u4").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 2f", "in_pos", "in_uv")], index_buffer=ibo).render()

    # a wall at x = 9, y in [-1, 3], receding from z = -1 to z = -120, as a 4 x 30 grid of quads
    ys, zs = np.linspace(-1, 3, 5), -np.geomspace(4, 120, 31)
    pos, col = [], []
    for z in zs:
        for y in ys:
            pos.append((9.0, y, z))
            t = np.log(-z / 4) / np.log(30)
            col.append((0.9 * (1 - t) + 0.1, 0.2 + 0.2 * (y + 1), 0.3 + 0.7 * t))
    idx = []
    for k in range(len(zs) - 1):
        for j in range(len(ys) - 1):
            a = k * len(ys) + j
            idx += [a, a + len(ys), a + 1, a + 1, a + len(ys), a + len(ys) + 1]
    draw_coloured(ctx, color_program(ctx, mvp), np.hstack([pos, col]), idx)
    return fbo
