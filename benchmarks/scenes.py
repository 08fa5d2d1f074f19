"""Benchmark scenes. Each is a function (ctx) -> (frame, triangles, pixels): `frame()` draws one frame and
returns its RGBA bytes; it runs unchanged on the emulator and on a moderngl context."""
import numpy as np

from pipeline import BLEND, CULL_FACE, DEFAULT_BLENDING, DEPTH_TEST, LINES  # moderngl's values: the scenes run on both
from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, perspective, scale, translate


def uv_sphere(n_lat, n_lon):
    """Vertices (x y z, nx ny nz, r g b) and triangle indices of a unit sphere: 2 * n_lat * n_lon triangles."""
    theta = np.linspace(0, np.pi, n_lat + 1)
    phi = np.linspace(0, 2 * np.pi, n_lon + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    positions = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    a = (np.arange(n_lat)[:, None] * (n_lon + 1) + np.arange(n_lon)[None, :]).reshape(-1)
    b = a + n_lon + 1
    indices = np.stack([a, b, a + 1, a + 1, b, b + 1], 1).reshape(-1)
    return np.concatenate([positions, positions, positions * 0.5 + 0.5], 1).astype("f4"), indices.astype("i4")






def _sphere_grid(ctx, size, n_lat, grid, shader="color"):
    """grid x grid spheres of 2 * n_lat * 2 * n_lat triangles, in perspective, filling the framebuffer."""
    vertices, indices = uv_sphere(n_lat, 2 * n_lat)
    prog = library_program(ctx, shader)
    content = ([(ctx.buffer(vertices.tobytes()), "3f 12x 3f", "in_pos", "in_color")] if shader == "color" else
               [(ctx.buffer(vertices.tobytes()), "3f 3f 3f", "in_pos", "in_normal", "in_color")])
    vao = ctx.vertex_array(prog, content, index_buffer=ctx.buffer(indices.tobytes()))
    fbo = ctx.simple_framebuffer(size)
    projection = perspective(40, size[0] / size[1], 1.0, 20.0)
    half_height = np.tan(np.radians(20)) * 6.0
    cell = 2 * half_height / grid
    models = [translate((i - (grid - 1) / 2) * cell * size[0] / size[1] * 0.95, (j - (grid - 1) / 2) * cell, -6.0)
              @ scale(cell * 0.5) for i in range(grid) for j in range(grid)]
    if shader == "lit":
        prog["light_dir"].value = (0.4, 0.7, 0.6)
        prog["eye_pos"].value = (0.0, 0.0, 0.0)
        prog["ambient"].value = 0.15
        prog["shininess"].value = 24.0

    def frame():
        fbo.use()
        ctx.enable(DEPTH_TEST | CULL_FACE)
        fbo.clear(0.05, 0.05, 0.08, 1.0, depth=1.0)
        for model in models:
            prog["mvp"].write(column_major(projection @ model))
            if shader == "lit":
                prog["model"].write(column_major(model))
                # the normal matrix transpose(inverse(model)), column-major: inverse(model) row-major
                prog["normal_matrix"].write(np.linalg.inv(model[:3, :3]).astype("f4").tobytes())
            vao.render()
        return fbo.read(components=4)

    return frame, len(indices) // 3 * grid * grid, size[0] * size[1]


def overdraw(ctx, size=(1280, 720), layers=32):
    """Full-screen layers drawn back to front with the depth test: every layer passes and shades."""
    rng = np.random.default_rng(3)
    rows = []
    for k in range(layers):
        z = 0.9 - 1.8 * k / layers
        colour = rng.random(3)
        corners = [(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)]
        rows += [(x * 1.1, y * 1.1, z, *(colour * (0.7 + 0.15 * (x + y)))) for x, y in corners]
    prog = library_program(ctx, "color")
    vao = ctx.vertex_array(prog, [(ctx.buffer(np.array(rows, "f4").tobytes()), "3f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer(size)
    prog["mvp"].write(column_major(np.identity(4)))

    def frame():
        fbo.use()
        ctx.enable(DEPTH_TEST)
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        vao.render()
        return fbo.read(components=4)

    return frame, 2 * layers, size[0] * size[1]


def many_draws(ctx, size=(1024, 768), draws=1000):
    """1,000 draw calls of a small mesh, each with its own matrix."""
    vertices, indices = uv_sphere(6, 12)
    prog = library_program(ctx, "color")
    vao = ctx.vertex_array(prog, [(ctx.buffer(vertices.tobytes()), "3f 12x 3f", "in_pos", "in_color")],
                           index_buffer=ctx.buffer(indices.tobytes()))
    fbo = ctx.simple_framebuffer(size)
    rng = np.random.default_rng(5)
    matrices = [column_major(translate(*rng.uniform(-0.95, 0.95, 2), rng.uniform(-0.9, 0.9)) @ scale(0.04)
                             @ np.diag([size[1] / size[0], 1, 1, 1])) for _ in range(draws)]

    def frame():
        fbo.use()
        ctx.enable(DEPTH_TEST | CULL_FACE)
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        for m in matrices:
            prog["mvp"].write(m)
            vao.render()
        return fbo.read(components=4)

    return frame, len(indices) // 3 * draws, size[0] * size[1]


def particle_quads(rng, count, size, radius_pixels):
    """Rows (x, y, u, v, r, g, b, a) of `count` quads (two triangles each) of about radius_pixels around random
    centres of a framebuffer of `size`, for the particle shader."""
    centres = rng.uniform(-1.0, 1.0, (count, 2))
    radius = rng.uniform(0.5, 1.0, (count, 1)) * 2 * radius_pixels / np.array(size)
    colour = np.concatenate([rng.uniform(0.2, 1.0, (count, 3)), rng.uniform(0.3, 0.9, (count, 1))], axis=1)
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)], "f4")
    xy = centres[:, None, :] + corners[None] * radius[:, None, :]
    uv = np.broadcast_to(corners, (count, 6, 2))
    rgba = np.broadcast_to(colour[:, None, :], (count, 6, 4))
    return np.concatenate([xy, uv, rgba], axis=2).astype("f4").reshape(-1, 8)


def particles(ctx, size=(1280, 720), count=5000):
    """Alpha-blended soft particles: `count` quads about 16 pixels across, back to front over the frame."""
    rows = particle_quads(np.random.default_rng(4), count, size, 8.0)
    prog = library_program(ctx, "particle")
    vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 2f 4f", "in_pos", "in_uv", "in_color")])
    fbo = ctx.simple_framebuffer(size)

    def frame():
        fbo.use()
        ctx.enable_only(BLEND)
        ctx.blend_func = DEFAULT_BLENDING
        fbo.clear(0.05, 0.1, 0.2, 1.0)
        vao.render()
        ctx.enable_only(0)
        return fbo.read(components=4)

    return frame, 2 * count, size[0] * size[1]


def lines(ctx, size=(1920, 1080), count=20000):
    """A wireframe-like tangle: `count` lines of every slope, 20 to 200 pixels long, 1 and 2 pixels wide, with
    the depth test."""
    rng = np.random.default_rng(6)
    start = rng.uniform(-1, 1, (count, 2))
    direction = rng.normal(size=(count, 2))
    length = rng.uniform(20, 200, (count, 1)) * 2 / np.array(size)
    end = start + direction / np.linalg.norm(direction, axis=1, keepdims=True) * length
    z = rng.uniform(-0.9, 0.9, (count, 1))
    ends = np.stack([np.concatenate([start, z], 1), np.concatenate([end, z], 1)], 1).reshape(-1, 3)
    colours = np.repeat(rng.uniform(0.2, 1.0, (count, 3)), 2, axis=0)
    rows = np.concatenate([ends, colours], 1).astype("f4")
    prog = library_program(ctx, "color")
    prog["mvp"].write(column_major(np.identity(4)))
    vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "3f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer(size)

    def frame():
        fbo.use()
        ctx.enable_only(DEPTH_TEST)
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        for width in (1.0, 2.0):
            ctx.line_width = width
            vao.render(LINES, vertices=count, first=0 if width == 1.0 else count)
        ctx.line_width = 1.0
        return fbo.read(components=4)

    return frame, count, size[0] * size[1]


def _floor(ctx, size, shader, texture_size=256):
    """A plane to the horizon filling the lower half of the frame, textured with a mipmapped checkerboard of
    texture_size^2 texels; the far half of the frame a sky of the same plane seen from below."""
    prog = library_program(ctx, shader)
    rows = np.array([(-40, -1, 1, 0, 0), (40, -1, 1, 1, 0), (40, -1, -80, 1, 1),
                     (-40, -1, 1, 0, 0), (40, -1, -80, 1, 1), (-40, -1, -80, 0, 1)], "f4")
    rows = np.concatenate([rows, rows * np.array([1, -1, 1, 1, 1], "f4")[None, :]])
    normals = np.tile(np.array([0, 1, 0], "f4"), (len(rows), 1))
    normals[6:] *= -1
    y, x = np.mgrid[0:texture_size, 0:texture_size]
    texels = np.stack([(x // 16 + y // 16) % 2 * 180 + 40, x * 255 // texture_size, y * 255 // texture_size,
                       np.full_like(x, 255)], axis=-1).astype("u1")
    texture = ctx.texture((texture_size, texture_size), 4, texels.tobytes())
    texture.build_mipmaps()
    projection = perspective(60, size[0] / size[1], 0.1, 100.0)
    prog["mvp"].write(column_major(projection))
    if shader == "textured":
        prog["tint"].value = (1.0, 1.0, 1.0, 1.0)
        prog["uv_transform"].value = (40.0, 40.0, 0.0, 0.0)
        content = [(ctx.buffer(rows.tobytes()), "3f 2f", "in_pos", "in_uv")]
    else:
        prog["model"].write(column_major(np.identity(4)))
        prog["normal_matrix"].write(np.identity(3, "f4").tobytes())
        prog["uv_scale"].value = 40.0
        prog["bump_height"].value = 0.02
        prog["light_dir"].value = (0.3, 0.8, 0.5)
        prog["eye_pos"].value = (0.0, 0.0, 0.0)
        prog["shininess"].value = 16.0
        content = [(ctx.buffer(np.concatenate([rows[:, :3], normals, rows[:, 3:]], 1).astype("f4").tobytes()),
                    "3f 3f 2f", "in_pos", "in_normal", "in_uv")]
    vao = ctx.vertex_array(prog, content)
    fbo = ctx.simple_framebuffer(size)

    def frame():
        fbo.use()
        texture.use(0)
        ctx.enable_only(DEPTH_TEST)          # no culling: the ceiling's triangles face away
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        vao.render()
        return fbo.read(components=4)

    return frame, 4, size[0] * size[1]


SCENES = {
    "triangle-bound: 1M-triangle sphere, 1024x1024": lambda ctx: _sphere_grid(ctx, (1024, 1024), 500, 1),
    "balanced: 16 x 20k-triangle spheres, 1920x1080": lambda ctx: _sphere_grid(ctx, (1920, 1080), 71, 4),
    "fill-bound: 4 large spheres, 1920x1080": lambda ctx: _sphere_grid(ctx, (1920, 1080), 20, 2),
    "overdraw: 32 full-screen layers, 1280x720": lambda ctx: overdraw(ctx),
    "many draws: 1000 x 144-triangle mesh, 1024x768": lambda ctx: many_draws(ctx),
    "large framebuffer: 4 spheres, 3840x2160": lambda ctx: _sphere_grid(ctx, (3840, 2160), 40, 2),
    "per-pixel lit: 4 Blinn-Phong spheres, 1920x1080": lambda ctx: _sphere_grid(ctx, (1920, 1080), 40, 2, "lit"),
    "textured: trilinear 256x256 to the horizon, 1920x1080": lambda ctx: _floor(ctx, (1920, 1080), "textured"),
    "derivatives: bump-mapped planes, 1920x1080": lambda ctx: _floor(ctx, (1920, 1080), "bump_mapped"),
    "particles: 5000 alpha-blended quads, 1280x720": lambda ctx: particles(ctx),
    "lines: 20k lines of widths 1 and 2, 1920x1080": lambda ctx: lines(ctx),
}
