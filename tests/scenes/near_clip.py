"""Near-plane clipping with vertices behind the camera (w < 0).

A 112x84 perspective view from inside a scene: every triangle has at least
one vertex behind the eye (negative w in clip space), so it must be clipped
against z = -w (GL's near plane) before the divide; a triangle straddling the
eye plane w = 0 without clipping would wrap around through infinity.

* a floor grid of large triangles running from 20 units behind the camera to
  60 in front;
* three "gates" (tall triangles) that pass beside and above the camera, with
  vertices behind it and in front of it;
* a triangle entirely behind the camera (must vanish: all vertices outside
  the near plane) and one whose vertices lie exactly on the near plane.

Depth test on; colours per vertex (the library `color` shader), so the
clipper's attribute interpolation shows in the bytes.
"""
import moderngl
import numpy as np

from pipeline.transforms import perspective

from _scene_helpers import color_program, draw_coloured, framebuffer

SIZE = (112, 84)
BACKGROUND = (0, 0, 0, 0)
NEAR, FAR = 0.5, 100.0


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)

    tris = []  # (position, colour) per vertex, three per triangle; camera at the origin looking down -z
    # floor y = -1.5: a 6 x 4 grid of quads over x in [-30, 30], z in [-60, 20] (z > 0 is behind the eye)
    xs, zs = np.linspace(-30, 30, 7), np.linspace(20, -60, 5)
    for i in range(len(xs) - 1):
        for k in range(len(zs) - 1):
            a, b = (xs[i], -1.5, zs[k]), (xs[i + 1], -1.5, zs[k])
            c, d = (xs[i], -1.5, zs[k + 1]), (xs[i + 1], -1.5, zs[k + 1])
            shade = 0.3 + 0.6 * ((i + k) % 2)
            for p in (a, b, d, a, d, c):
                tris.append((p, (shade, 0.25 + 0.01 * p[2], 0.5 + 0.4 * np.sin(p[0]))))
    # gates: from behind the camera, past it, to far in front
    for x, col in ((-2.0, (1.0, 0.2, 0.2)), (1.5, (0.2, 1.0, 0.3)), (0.3, (0.3, 0.4, 1.0))):
        y = 1.2 if x == 0.3 else -1.5
        tris += [((x, y, 6.0), col), ((x + 0.5, 4.0, -25.0), (1.0, 1.0, 1.0)), ((x, -1.0, -8.0), (0.0, 0.0, 0.0))]
    # a sheet that crosses the near plane obliquely, right in front of the eye
    tris += [((-3.0, -0.2, 0.4), (1, 1, 0)), ((3.0, 0.4, -1.5), (0, 1, 1)), ((0.0, 0.8, -0.1), (1, 0, 1))]
    # entirely behind the camera: clipped away
    tris += [((-1, -1, 2.0), (1, 1, 1)), ((1, -1, 2.0), (1, 1, 1)), ((0, 1, 3.0), (1, 1, 1))]
    # on the near plane itself (z = -NEAR exactly in eye space)
    tris += [((-0.1, -0.2, -NEAR), (1, 0.5, 0)), ((0.02, -0.2, -NEAR), (1, 0.5, 0)), ((-0.05, -0.1, -NEAR), (1, 0.5, 0))]

    prog = color_program(ctx, perspective(70.0, SIZE[0] / SIZE[1], NEAR, FAR))
    draw_coloured(ctx, prog, [p + tuple(c) for p, c in tris])
    return fbo
