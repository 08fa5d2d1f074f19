"""Benchmark scenes: each a function (ctx, size) -> frame callable, run unchanged on both contexts."""
import numpy as np

from pipeline.scene import library_program

DEPTH_TEST, CULL_FACE = 2, 4  # the same values in moderngl and pipeline


def uv_sphere(n_lat, n_lon):
    """Vertices (x y z r g b) and triangle indices of a unit sphere."""
    theta = np.linspace(0, np.pi, n_lat + 1)
    phi = np.linspace(0, 2 * np.pi, n_lon + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    positions = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    a = (np.arange(n_lat)[:, None] * (n_lon + 1) + np.arange(n_lon)[None, :]).reshape(-1)
    b = a + n_lon + 1
    indices = np.stack([a, b, a + 1, a + 1, b, b + 1], 1).reshape(-1)
    return np.concatenate([positions, positions * 0.5 + 0.5], 1).astype("f4"), indices.astype("i4")


def spheres(ctx, size, n_lat, grid):
    """grid x grid spheres of 2*n_lat*n_lat*2 triangles each, filling the framebuffer."""
    vertices, indices = uv_sphere(n_lat, 2 * n_lat)
    prog = library_program(ctx, "color")
    vao = ctx.vertex_array(prog, [(ctx.buffer(vertices.tobytes()), "3f 3f", "in_pos", "in_color")],
                           index_buffer=ctx.buffer(indices.tobytes()))
    fbo = ctx.simple_framebuffer(size)
    fbo.use()
    ctx.enable(DEPTH_TEST | CULL_FACE)
    matrices = []
    for i in range(grid):
        for j in range(grid):
            m = np.diag([0.95 / grid, 0.95 / grid, 0.5, 1.0]).astype("f4")
            m[0, 3] = (2 * i + 1) / grid - 1
            m[1, 3] = (2 * j + 1) / grid - 1
            matrices.append(m.T.tobytes())  # column-major

    def frame():
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        for m in matrices:
            prog["mvp"].write(m)
            vao.render()
        return fbo.read(components=4)

    return frame, len(indices) // 3 * grid * grid


SCENES = {
    "triangle-bound: 1M-triangle sphere, 1024x1024": lambda ctx: spheres(ctx, (1024, 1024), 500, 1),
    "balanced: 16 x 20k-triangle spheres, 1920x1080": lambda ctx: spheres(ctx, (1920, 1080), 71, 4),
    "fill-bound: 4 large spheres, 1920x1080": lambda ctx: spheres(ctx, (1920, 1080), 20, 2),
}
