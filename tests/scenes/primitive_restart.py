"""Primitive restart, which moderngl turns on with index 0xFFFFFFFF: in a draw of 4-byte indices each such index
ends the primitive and the next vertices start a new one (Mesa draws each run between them as a draw of its own).
One band of the picture per mode: a grid of triangle-strip rows and fans, triangle and line lists cut in the
middle of a primitive, line strips and loops, points; restarts at the start, at the end and twice in a row; some
vertices beyond the clip planes. One Python source: OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 84)
RESTART = 0xFFFFFFFF
MODES = (moderngl.TRIANGLE_STRIP, moderngl.TRIANGLE_FAN, moderngl.TRIANGLES, moderngl.LINE_STRIP,
         moderngl.LINE_LOOP, moderngl.LINES, moderngl.POINTS)


def vertex(in_pos: vec3, in_color: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_color


def fragment(v_color: vec3) -> vec4:
    return vec4(v_color, 1.0)


def _indices(rng, count):
    """Indices 0..count-1 in a random order, with restarts cut in: at the start, twice in a row, at the end."""
    order = list(rng.permutation(count))
    for at in sorted(rng.choice(np.arange(1, count), 5, replace=False), reverse=True):
        order.insert(int(at), RESTART)
    return [RESTART] + order[:count // 2] + [RESTART, RESTART] + order[count // 2:] + [RESTART]


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.1, 0.1, 0.1, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(5)
    band = SIZE[1] // len(MODES)
    ctx.point_size, ctx.line_width = 3.0, 2.0
    for row, mode in enumerate(MODES):
        ctx.viewport = (0, row * band, SIZE[0], band)
        count = 24
        positions = np.concatenate([rng.uniform(-1.15, 1.15, (count, 2)), rng.uniform(-0.9, 0.9, (count, 1))], axis=1)
        colours = rng.uniform(0.2, 1.0, (count, 3))
        vbo = ctx.buffer(np.concatenate([positions, colours], axis=1).astype("f4").tobytes())
        ibo = ctx.buffer(np.array(_indices(rng, count), "u4").tobytes())
        ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=ibo, index_element_size=4).render(
            mode)
    ctx.point_size, ctx.line_width = 1.0, 1.0
    ctx.disable(moderngl.DEPTH_TEST)
    return fbo
