"""Shared edges and vertices of dense indexed meshes.

Two meshes in a 128x96 framebuffer, no depth test:

* a 48x36-quad grid whose inner vertices are jittered (seeded), so the shared
  edges run at every slope; drawn with a *flat* colour per triangle (the
  provoking = last vertex's colour), so a pixel owned by the wrong one of two
  neighbouring triangles shows as a wrong colour, and a pixel covered by none
  (a crack) shows the background;
* a dense UV sphere (30 rings x 48 segments, vertices converging at the
  poles) on top, drawn with the library `color` shader (smooth colours).

The fill rule must give every pixel centre to exactly one triangle of a mesh.
"""
import moderngl
import numpy as np

from _scene_helpers import color_program, draw_coloured, flat_program, framebuffer, uv_sphere

SIZE = (128, 96)
BACKGROUND = (0, 0, 0, 0)


def grid(nx, ny, rng):
    xs = np.linspace(-0.97, 0.97, nx + 1)
    ys = np.linspace(-0.95, 0.95, ny + 1)
    gx, gy = np.meshgrid(xs, ys)
    jitter = rng.uniform(-0.35, 0.35, size=(2,) + gx.shape) * np.array([xs[1] - xs[0], ys[1] - ys[0]])[:, None, None]
    jitter[:, 0, :] = jitter[:, -1, :] = jitter[:, :, 0] = jitter[:, :, -1] = 0.0  # keep the border straight
    pos = np.stack([gx + jitter[0], gy + jitter[1]], axis=-1).reshape(-1, 2)
    indices = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 1, a + nx + 2
            # alternate the diagonal so edges of both orientations meet
            indices += [a, b, d, a, d, c] if (i + j) % 2 else [a, b, c, b, d, c]
    return pos, np.array(indices)


def sphere(rings, segments, centre, radius, aspect):
    """The unit sphere mirrored in z (so its triangles are listed the other way round), tilted so the pole
    is visible, projected orthographically (z into [-1, 1]); colours from the mirrored position."""
    unit, indices = uv_sphere(rings, segments)
    pos, col = [], []
    t = np.radians(50)
    for x, y, z in unit:
        p = np.array([x, y, -z])
        q = np.array([p[0], p[1] * np.cos(t) - p[2] * np.sin(t), p[1] * np.sin(t) + p[2] * np.cos(t)])
        pos.append((centre[0] + radius * q[0] / aspect, centre[1] + radius * q[1], 0.5 * q[2]))
        col.append(0.5 + 0.5 * p)
    return np.array(pos), np.array(col), indices.reshape(-1, 3)[:, [0, 2, 1]].reshape(-1)


def render(ctx):
    rng = np.random.default_rng(1234)
    fbo = framebuffer(ctx, SIZE)

    # 1. the jittered grid, flat colours
    pos, indices = grid(48, 36, rng)
    colours = rng.uniform(0.15, 1.0, size=(len(pos), 3))
    prog = flat_program(ctx)
    vbo = ctx.buffer(np.hstack([pos, colours]).astype("f4").tobytes())
    ibo = ctx.buffer(indices.astype("u4").tobytes())
    ctx.vertex_array(prog, [(vbo, "2f 3f", "in_pos", "in_color")], index_buffer=ibo).render(moderngl.TRIANGLES)

    # 2. the dense sphere, smooth colours, 16-bit indices
    pos, col, indices = sphere(30, 48, (0.25, -0.05), 0.8, SIZE[0] / SIZE[1])
    draw_coloured(ctx, color_program(ctx), np.hstack([pos, col]), indices, index_size=2)
    return fbo
