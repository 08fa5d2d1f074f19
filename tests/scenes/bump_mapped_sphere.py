"""The library's `bump_mapped` shader: a sphere whose lighting shows bumps the geometry does not have, as
the course's bump-mapping section describes: a height map's partial derivatives perturb the normal (here
the fragment stage's dFdx and dFdy of the looked-up height and of the surface position). The height map is
mipmapped and sampled trilinear. 128x128, depth test, back-face culling."""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer

SIZE = (128, 128)
EYE = np.array([0.0, 0.4, 3.2])


def sphere(rings, segments):
    """Positions (= normals) and texture coordinates of a UV sphere, indexed."""
    theta = np.pi * np.arange(rings + 1) / rings
    phi = 2 * np.pi * np.arange(segments + 1) / segments
    t, p = np.meshgrid(theta, phi, indexing="ij")
    positions = np.stack([np.sin(t) * np.cos(p), np.cos(t), -np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    uv = np.stack([p / (2 * np.pi), 1 - t / np.pi], axis=-1).reshape(-1, 2)
    a = (np.arange(rings)[:, None] * (segments + 1) + np.arange(segments)[None, :]).reshape(-1)
    b = a + segments + 1
    indices = np.stack([a, b, a + 1, a + 1, b, b + 1], axis=1).reshape(-1)
    return positions, uv, indices


def height_map(size):
    """Round bumps on a grid, with a ripple: red is the height, green and blue tint the surface."""
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size
    cells = np.hypot((x * 8) % 1 - 0.5, (y * 4) % 1 - 0.5)
    height = np.clip(1 - cells * 2.2, 0, 1) ** 1.5 + 0.15 * np.sin(x * 60)
    texels = np.empty((size, size, 4), np.uint8)
    texels[..., 0] = np.clip(height * 200, 0, 255)
    texels[..., 1] = (x * 255).astype(np.uint8)
    texels[..., 2] = (y * 255).astype(np.uint8)
    texels[..., 3] = 255
    return texels


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    prog = library_program(ctx, "bump_mapped")
    positions, uv, indices = sphere(32, 48)
    model = np.identity(4)
    prog["mvp"].write(column_major(perspective(40.0, 1.0, 0.5, 10.0) @ look_at(EYE, (0, 0, 0)) @ model))
    prog["model"].write(column_major(model))
    prog["normal_matrix"].write(column_major(np.identity(3)))
    prog["uv_scale"].value = 1.0
    prog["bump_height"].value = 0.25
    light = np.array([-0.6, 0.7, 0.8])
    prog["light_dir"].value = tuple(light / np.linalg.norm(light))
    prog["eye_pos"].value = tuple(EYE)
    prog["shininess"].value = 24.0
    heights = ctx.texture((128, 128), 4, height_map(128).tobytes())
    heights.build_mipmaps()
    heights.use(0)
    prog["heights"].value = 0
    rows = np.hstack([positions, positions, uv]).astype("f4")
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "3f 3f 2f", "in_pos", "in_normal", "in_uv")],
                     index_buffer=ctx.buffer(indices.astype("u4").tobytes())).render()
    return fbo
