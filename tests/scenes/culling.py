"""Back-face culling with mixed winding, several settings in one framebuffer.

A 160x64 framebuffer split into five columns. Each column gets one draw of the
same pattern: a 4x4 grid of triangles of which every other one is wound
clockwise (on screen), coloured by winding in the vertex data (orange = CCW,
teal = CW, with a per-vertex shade so interpolation shows). The settings per
draw, left to right:

    1. culling off                       (all 16 drawn)
    2. cull 'back',  front_face 'ccw'    (CCW ones drawn)
    3. cull 'front', front_face 'ccw'    (CW ones drawn)
    4. cull 'back',  front_face 'cw'     (CW ones drawn)
    5. cull 'front_and_back'             (nothing drawn), then 'front' with
       front_face 'cw' over the same column shifted down a little (CCW drawn)

No depth buffer.
"""
import moderngl
import numpy as np

from _scene_helpers import color_program, draw_coloured, framebuffer

SIZE = (160, 64)
BACKGROUND = (0, 0, 0, 0)


def pattern(column):
    """Vertex data (3f pos, 3f colour) of the 4x4 triangle grid in a column (32 pixels wide)."""
    rows = []
    x_left = -1.0 + column * 0.4
    for j in range(4):
        for i in range(4):
            x0, y0 = x_left + 0.02 + i * 0.095, -0.9 + j * 0.45
            tri = [(x0, y0), (x0 + 0.09, y0 + 0.05), (x0 + 0.02, y0 + 0.4)]  # CCW
            cw = (i + j) % 2 == 1
            if cw:
                tri = [tri[0], tri[2], tri[1]]
            base = np.array((0.1, 0.75, 0.7) if cw else (1.0, 0.55, 0.1))
            for k, (x, y) in enumerate(tri):
                rows.append((x, y, 0.0, *(base * (0.6 + 0.2 * k))))
    return np.array(rows, dtype="f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    prog = color_program(ctx)

    ctx.disable(moderngl.CULL_FACE)
    draw_coloured(ctx, prog, pattern(0))
    ctx.enable(moderngl.CULL_FACE)
    for column, (cull, front) in enumerate((("back", "ccw"), ("front", "ccw"), ("back", "cw")), start=1):
        ctx.cull_face, ctx.front_face = cull, front
        draw_coloured(ctx, prog, pattern(column))
    ctx.cull_face, ctx.front_face = "front_and_back", "ccw"
    draw_coloured(ctx, prog, pattern(4))
    ctx.cull_face, ctx.front_face = "front", "cw"
    shifted = pattern(4)
    shifted[:, 1] -= 0.05
    draw_coloured(ctx, prog, shifted)
    ctx.cull_face, ctx.front_face = "back", "ccw"
    ctx.disable(moderngl.CULL_FACE)
    return fbo
