"""Slivers and sub-pixel triangles.

Positions are in window pixels (converted to NDC on the CPU; the framebuffer
is 128x64, powers of two, so pixel centres (i + 0.5, j + 0.5) are exact in
float32 NDC too), drawn with a pass-through shader:

1. needles: a fan of 24 triangles 0.15 to 0.6 pixels wide and ~30 long
   around a centre, at every angle, so coverage depends on each edge
   function's sign at single pixel centres;
2. sub-pixel triangles: a seeded field of 300 triangles 0.2 to 1.2 pixels
   across at random sub-pixel positions (most cover no pixel centre, some
   one or two);
3. vertices exactly on pixel centres: a fan of 8 triangles around the pixel
   centre (96.5, 40.5), whose edges run through pixel centres horizontally,
   vertically and diagonally, and a strip of 1-pixel-high and 1-pixel-wide
   triangles, so the tie-break (top-left style) rule decides which triangle
   owns a shared centre;
4. degenerate triangles (zero area after snapping): drawn, cover nothing.

Colours are flat per triangle (distinct per triangle), so a pixel given to
the wrong one of two neighbours shows.
"""
import moderngl
import numpy as np

from _scene_helpers import flat_program, framebuffer

SIZE = (128, 64)
BACKGROUND = (0, 0, 0, 0)


def render(ctx):
    rng = np.random.default_rng(77)
    w, h = SIZE
    tris = []  # three (x, y) window positions per triangle

    # 1. needles around (32, 32)
    cx, cy = 32.3, 31.8
    for k in range(24):
        a = 2 * np.pi * k / 24 + 0.05
        d, n = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
        width = 0.15 + 0.45 * (k % 4) / 3
        base = np.array([cx, cy]) + 3.0 * d
        tip = np.array([cx, cy]) + 30.0 * d
        tris.append((base - 0.5 * width * n, base + 0.5 * width * n, tip))
    # 2. sub-pixel triangles in the box x in [66, 88], y in [4, 60]
    for _ in range(300):
        c = rng.uniform((66, 4), (88, 60))
        size = rng.uniform(0.2, 1.2)
        tris.append(tuple(c + size * rng.uniform(-0.5, 0.5, 2) for _ in range(3)))
    # 3a. a fan around the pixel centre (96.5, 40.5) with vertices on pixel centres
    centre = np.array([96.5, 40.5])
    ring = [(6, 0), (6, 6), (0, 6), (-6, 6), (-6, 0), (-6, -6), (0, -6), (6, -6)]
    for i in range(8):
        tris.append((centre, centre + ring[i], centre + ring[(i + 1) % 8]))
    # 3b. strips of 1-pixel-high and 1-pixel-wide triangles on pixel centres
    for i in range(10):
        x0 = 92.5 + 3 * i
        tris.append(((x0, 20.5), (x0 + 3, 20.5), (x0 + 1, 21.5)))  # horizontal base on the centre row
        tris.append(((x0 + 3, 20.5), (x0 + 1, 21.5), (x0 + 4, 21.5)))
        y0 = 2.5 + 1.5 * i
        tris.append(((120.5, y0), (121.5, y0 + 1.5), (120.5, y0 + 3)))  # vertical edge through centres
    # 4. degenerate: collinear, and two vertices equal
    tris.append(((10.5, 60.5), (20.5, 60.5), (30.5, 60.5)))
    tris.append(((10.25, 55.0), (10.25, 55.0), (30.0, 50.0)))

    pos = np.array(tris, dtype=np.float64).reshape(-1, 2)
    ndc = pos / np.array([w, h]) * 2.0 - 1.0
    colours = np.repeat(rng.uniform(0.2, 1.0, size=(len(tris), 3)), 3, axis=0)
    data = np.hstack([ndc, colours]).astype("f4")

    fbo = framebuffer(ctx, SIZE)
    prog = flat_program(ctx)
    vbo = ctx.buffer(data.tobytes())
    ctx.vertex_array(prog, [(vbo, "2f 3f", "in_pos", "in_color")]).render(moderngl.TRIANGLES)
    return fbo
