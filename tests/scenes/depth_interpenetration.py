"""Interpenetrating surfaces under the depth test, with several depth functions.

112x84, perspective, the library `color` shader. In draw order:

1. three tilted quads that cut through each other, depth_func '<' (default):
   their intersection lines are decided by the 24-bit depth values;
2. the first quad again, in white-ish, with depth_func '==': it repaints
   exactly the pixels where that quad won in step 1 (same vertices, same z);
3. a quad cutting through the others with depth_func '>': drawn only where
   it lies *behind* what is there (paints the far side of the intersections);
4. a quad with the depth mask off, depth_func '<=': its colour lands where it
   is in front, but it writes no depth, so ...
5. ... a last quad with '<' behind it overwrites it where the last quad is in
   front of the depth left by steps 1-3;
6. draws with '!=' and '>=', and with '0' (never: draws nothing) and '1'
   (always: paints over everything) in small corners.
"""
import moderngl
import numpy as np

from pipeline.transforms import perspective

from _scene_helpers import color_program, draw_coloured, framebuffer

SIZE = (112, 84)
BACKGROUND = (0, 0, 0, 0)


def quad(centre, u, v, colours):
    """Two triangles centre +- u +- v, with a colour per corner."""
    centre, u, v = (np.asarray(a, float) for a in (centre, u, v))
    corners = [centre - u - v, centre + u - v, centre + u + v, centre - u + v]
    rows = [np.hstack([corners[i], colours[i]]) for i in (0, 1, 2, 0, 2, 3)]
    return np.array(rows, dtype="f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
    prog = color_program(ctx, perspective(50.0, SIZE[0] / SIZE[1], 1.0, 20.0))

    def draw(data, depth_func):
        ctx.depth_func = depth_func
        draw_coloured(ctx, prog, data)

    red = [(1, 0.2, 0.1), (0.8, 0.1, 0.1), (1, 0.4, 0.3), (0.7, 0.2, 0.2)]
    green = [(0.1, 0.9, 0.2), (0.3, 1, 0.3), (0.1, 0.6, 0.1), (0.2, 0.8, 0.4)]
    blue = [(0.2, 0.3, 1), (0.1, 0.1, 0.8), (0.3, 0.5, 1), (0.1, 0.2, 0.6)]
    a = quad((0, 0, -6), (2.2, 0, 1.5), (0, 1.4, 0), red)            # tilted about y
    b = quad((0.2, 0, -6), (2.2, 0, -1.2), (0, 1.5, 0.4), green)     # tilted the other way
    c = quad((-0.1, 0.1, -6), (2.3, 0, 0), (0, 1.2, 1.8), blue)      # tilted about x
    draw(a, "<")
    draw(b, "<")
    draw(c, "<")
    draw(quad((0, 0, -6), (2.2, 0, 1.5), (0, 1.4, 0), [(0.95, 0.9, 0.85)] * 4), "==")
    draw(quad((0, -0.4, -6.3), (2.4, 0, 0.3), (0, 0.6, 0), [(1, 1, 0), (1, 0.6, 0), (0.9, 1, 0.2), (1, 0.8, 0)]), ">")

    fbo.depth_mask = False
    draw(quad((-0.9, 0.6, -5.6), (1.0, 0.1, 0), (0, 0.7, 0.9), [(0, 1, 1)] * 2 + [(0.3, 0.8, 0.9)] * 2), "<=")
    fbo.depth_mask = True
    draw(quad((-0.9, 0.7, -6.2), (1.2, 0, 0.4), (0, 0.6, 0), [(1, 0, 1), (0.6, 0, 0.8), (0.9, 0.3, 1), (0.7, 0, 0.6)]), "<")

    draw(quad((2.4, 1.6, -6.5), (0.5, 0, 0.3), (0, 0.4, 0), [(0.5, 0.5, 0.5)] * 4), "!=")
    draw(quad((-2.4, -1.6, -6.5), (0.5, 0, -0.3), (0, 0.4, 0), [(1, 0.5, 0.2)] * 4), ">=")
    draw(quad((-2.4, 1.6, -5.0), (0.5, 0, 0), (0, 0.4, 0), [(1, 1, 1)] * 4), "0")
    draw(quad((2.4, -1.6, -15.0), (1.5, 0, 0), (0, 1.0, 0), [(0.6, 0.3, 0.9)] * 4), "1")
    return fbo
