"""An odd-sized framebuffer with offset viewports and geometry crossing their edges.

97x61 pixels (odd in both directions, not a multiple of any block size).

1. ctx.viewport = (13, 7, 61, 45): a colour-gradient triangle pair that
   overshoots NDC [-1, 1] on every side (clipped to the viewport's edges,
   which fall on odd pixel boundaries), plus a smaller triangle fully inside;
2. ctx.viewport = (70, 40, 40, 30), which itself runs past the framebuffer's
   right and top edges: a triangle crossing its left/bottom edges and the
   framebuffer's edges;
3. ctx.viewport = (-9, -5, 30, 24), starting left of and below the origin.

Everything through the library `color` shader, no depth.
"""
from _scene_helpers import color_program, draw_coloured, framebuffer

SIZE = (97, 61)
BACKGROUND = (0, 0, 0, 0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    prog = color_program(ctx)

    ctx.viewport = (13, 7, 61, 45)
    draw_coloured(ctx, prog, [(-1.3, -1.2, 0, 1, 0, 0), (1.25, -1.4, 0, 0, 1, 0), (1.1, 1.35, 0, 0, 0, 1),
                              (-1.3, -1.2, 0, 1, 0, 0), (1.1, 1.35, 0, 0, 0, 1), (-1.4, 1.2, 0, 1, 1, 0)])
    draw_coloured(ctx, prog, [(-0.5, -0.6, 0, 1, 1, 1), (0.4, -0.3, 0, 0.2, 0.2, 0.2), (-0.1, 0.7, 0, 0.9, 0.4, 0.1)])

    ctx.viewport = (70, 40, 40, 30)
    draw_coloured(ctx, prog, [(-1.6, -0.2, 0, 0, 1, 1), (1.7, -1.5, 0, 1, 0, 1), (0.9, 1.9, 0, 1, 1, 0)])

    ctx.viewport = (-9, -5, 30, 24)
    draw_coloured(ctx, prog, [(-0.4, -0.9, 0, 1, 0.5, 0), (1.3, 0.1, 0, 0, 0.5, 1), (0.2, 1.2, 0, 0.5, 1, 0.5)])
    return fbo
