"""TRIANGLE_STRIP and TRIANGLE_FAN, indexed and not, with `first` and `vertices`.

128x96, the library `color` shader, culling of back faces ON: a strip's odd
triangles are wound the other way in the vertex order, and GL (llvmpipe:
re-ordering (v1, v0, v2)) must turn them back so the whole strip faces front.
One vertex buffer holds a zig-zag strip (top-left), a fan (top-right) and a
second strip (bottom); index buffers pick sub-sequences. Draws:

1. strip, not indexed, first=2, vertices=9 (skips the first two vertices);
2. fan, not indexed, first=14 (the fan's centre), vertices=8;
3. strip, indexed (u2), with repeated indices making degenerate
   triangles between two pieces, first=1, vertices=12;
4. fan, indexed (u1), walking back along the arc (back-facing, culled) and
   then forwards again (drawn);
5. strips with odd and even vertex counts via vertices=, and one with an
   odd `first`, whose triangles all come out back-facing (culled).
"""
import moderngl
import numpy as np

from _scene_helpers import color_program, framebuffer

SIZE = (128, 96)
BACKGROUND = (0, 0, 0, 0)


def render(ctx):
    rows = []
    # 0..13: zig-zag strip along the top-left, CCW as a strip
    for k in range(14):
        x = -0.95 + 0.065 * k
        y = 0.7 + 0.2 * np.sin(k) if k % 2 == 0 else 0.15  # even vertices on top: CCW as a strip
        rows.append((x, y, 0.0, 0.3 + 0.05 * k, 0.9 - 0.05 * k, 0.4))
    # 14..23: a fan: centre then 9 points on an arc, CCW
    rows.append((0.5, 0.5, 0.0, 1.0, 1.0, 1.0))
    for k in range(9):
        a = np.radians(-20 + 25 * k)
        rows.append((0.5 + 0.42 * np.cos(a), 0.5 + 0.42 * np.sin(a), 0.0,
                     0.5 + 0.5 * np.cos(a), 0.2, 0.5 + 0.5 * np.sin(a)))
    # 24..39: a second strip, bottom
    for k in range(16):
        x = -0.9 + 0.12 * k
        y = -0.45 + 0.03 * k if k % 2 == 0 else -0.9 + 0.05 * k
        rows.append((x, y, 0.0, 0.2, 0.4 + 0.035 * k, 1.0 - 0.04 * k))
    vbo = ctx.buffer(np.array(rows, dtype="f4").tobytes())

    fbo = framebuffer(ctx, SIZE, enable=moderngl.CULL_FACE)
    prog = color_program(ctx)
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")])

    # 1. strip, first=2, vertices=9
    vao.render(moderngl.TRIANGLE_STRIP, vertices=9, first=2)
    # 2. fan from vertex 14, 8 vertices (6 triangles)
    vao.render(moderngl.TRIANGLE_FAN, vertices=8, first=14)

    # 3. indexed strip: a sub-strip of the bottom strip, two degenerate joins, a second piece
    strip_indices = [99, 24, 25, 26, 27, 28, 29, 29, 34, 34, 35, 36, 37]  # index 0 is skipped via first=1
    vbo_i = ctx.buffer(np.array([min(i, 39) for i in strip_indices], dtype="u2").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=vbo_i,
                     index_element_size=2).render(moderngl.TRIANGLE_STRIP, vertices=12, first=1)

    # 4. indexed fan (u1): centre 14, then the arc walked backwards 23 -> 19 (clockwise: culled), then
    # forwards again 19 -> 21 (counter-clockwise: drawn, over the fan of draw 2)
    fan_indices = [14, 23, 22, 21, 20, 19, 20, 21]
    ibo = ctx.buffer(np.array(fan_indices, dtype="u1").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=ibo,
                     index_element_size=1).render(moderngl.TRIANGLE_FAN)

    # 5. the bottom strip's tail with an odd count (7 vertices: 5 triangles), then a piece overlapping it
    # with an even count; an odd `first` (first=33) would start on a bottom vertex and be culled entirely
    vao.render(moderngl.TRIANGLE_STRIP, vertices=7, first=32)
    vao.render(moderngl.TRIANGLE_STRIP, vertices=6, first=30)
    vao.render(moderngl.TRIANGLE_STRIP, vertices=5, first=33)
    ctx.disable(moderngl.CULL_FACE)
    return fbo
