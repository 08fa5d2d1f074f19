"""Polygon offset as llvmpipe applies it to filled triangles (notes/llvmpipe-depth-state.md section 2): one
float32 offset per triangle, max(|dz/dx|, |dz/dy|) * factor + units * 2 / (2^24 - 1), added to every pixel's
z before the clamp and the Z24 conversion, and to gl_FragCoord.z unclamped. Each band draws coplanar pairs of
triangles (steep and shallow, clipped at the near plane too): the first without an offset, the second, in
another colour, with (factor, units) from the table, so the depth test shows which wins; then a band of the
bits of gl_FragCoord.z with an offset that pushes it past 1 and below 0. One Python source: OpenGL draws its
translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 64)
OFFSETS = [(1.0, 1.0), (-1.0, -1.0), (0.0, 1.0), (0.0, -1.0), (2.5, 0.0), (-2.5, 0.0), (0.5, -3.0),
           (-1.0, 4.0), (100.0, 0.0), (0.0, 5e6), (0.0, -5e6), (1e-3, 0.5)]
BANDS = len(OFFSETS) + 1


def vertex(in_pos: vec3, in_color: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_color


def fragment(v_color: vec3, gl_FragCoord: vec4, *, show_depth: bool) -> vec4:
    if show_depth:
        bits = floatBitsToUint(gl_FragCoord.z)
        return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                    float(bits & 255)) / 255.0
    return vec4(v_color, 1.0)


def triangles(rng, count):
    """Random triangles in clip space, steep in z some of them, a few through the near plane."""
    position = rng.uniform(-1.2, 1.2, (count, 3, 3))
    position[:, :, 2] = rng.uniform(-0.9, 0.9, (count, 1)) + rng.uniform(-0.6, 0.6, (count, 3)) * \
        rng.choice([0.0, 0.05, 1.0], (count, 1))
    position[::5, 0, 2] = -1.3                           # through the near plane: clipped
    return position.astype("f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    rng = np.random.default_rng(43)
    prog = program_pair(ctx, python=(vertex, fragment))
    height = SIZE[1] // BANDS
    for band, offset in enumerate(OFFSETS + [(1.0, 3e6)]):
        ctx.viewport = (0, band * height, SIZE[0], height)
        position = triangles(rng, 6)
        first = np.concatenate([position, np.broadcast_to([0.2, 0.6, 1.0], position.shape)], axis=2)
        second = np.concatenate([position, np.broadcast_to([1.0, 0.4, 0.1], position.shape)], axis=2)
        prog["show_depth"].value = band == len(OFFSETS)
        for rows, polygon_offset in ((first, (0.0, 0.0)), (second, offset)):
            ctx.polygon_offset = polygon_offset
            vbo = ctx.buffer(np.ascontiguousarray(rows, "f4").tobytes())
            ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")]).render()
        ctx.depth_func = "<=" if band % 2 else "<"
    ctx.polygon_offset = (0.0, 0.0)
    ctx.depth_func = "<"
    return fbo
