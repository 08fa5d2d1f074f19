"""Flat varyings under both provoking-vertex conventions (notes/llvmpipe-depth-state.md section 3): lists,
strips and fans of random triangles, both windings, some through the clip planes, drawn with a flat colour
and a flat int per vertex, under LAST_VERTEX_CONVENTION (left half) and FIRST_VERTEX_CONVENTION (right half).
The convention also changes the order of each strip and fan triangle's vertices, so the plane equations and
the clipper's polygons, which the smooth channel and the depth test show. One Python source: OpenGL draws
its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 64)
MODES = (moderngl.TRIANGLES, moderngl.TRIANGLE_STRIP, moderngl.TRIANGLE_FAN)


def vertex(in_pos: vec4, in_color: vec3, in_id: int) -> {"v_color": flat(vec3), "v_id": flat(int),
                                                          "v_shade": float}:
    return in_pos, in_color, in_id, in_pos.z * 0.5 + 0.5


def fragment(v_color: vec3, v_id: int, v_shade: float) -> vec4:
    return vec4(v_color.xy, float(v_id % 16) / 15.0, v_shade)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(7)
    band = SIZE[1] // len(MODES)
    for half, convention in enumerate((moderngl.LAST_VERTEX_CONVENTION, moderngl.FIRST_VERTEX_CONVENTION)):
        ctx.provoking_vertex = convention
        for row, mode in enumerate(MODES):
            ctx.viewport = (half * SIZE[0] // 2, row * band, SIZE[0] // 2, band)
            n = 12
            position = np.concatenate([rng.uniform(-1.3, 1.3, (n, 2)), rng.uniform(-1.2, 1.2, (n, 1)),
                                       rng.uniform(0.6, 1.6, (n, 1))], axis=1)
            if mode == moderngl.TRIANGLE_FAN:
                position[0] = (0.0, 0.0, 0.2, 1.0)
            position[:, :3] *= position[:, 3:]
            colour = rng.uniform(0, 1, (n, 3))
            ids = np.arange(n, dtype="i4") + 16 * row
            rows = np.concatenate([position, colour], axis=1).astype("f4")
            data = np.concatenate([rows.view("i4"), ids[:, None]], axis=1)
            vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
            ctx.vertex_array(prog, [(vbo, "4f 3f i", "in_pos", "in_color", "in_id")]).render(mode)
    ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
    return fbo
