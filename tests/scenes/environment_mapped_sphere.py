"""The library's `environment_mapped` shader: a mirror-like sphere reflecting a world it is not in, as the
course's environment-mapping section describes it: the environment stored "at infinity" in a cube map and
looked up along the reflected view ray, here mixed with a dark base colour by Schlick's Fresnel term (more
reflection at grazing angles). The cube map (sky, sun, horizon bands, checkered ground; 32x32 faces) is
mipmapped and sampled trilinear and seamless, with a level of detail per pixel from the reflected direction's
derivatives. 128x128, depth test, back-face culling."""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer, uv_sphere

SIZE = (128, 128)
EYE = np.array([0.3, 0.5, 3.0])
FACE = 32


def face_directions(face, size):
    """The direction through each texel centre of a cube face, rows from t = 0 (GL 3.3 table 3.19)."""
    t, s = (np.mgrid[0:size, 0:size] + 0.5) * 2 / size - 1
    one = np.ones_like(s)
    return np.stack([(one, -t, -s), (-one, -t, s), (s, one, t), (s, -one, -t), (s, -t, one), (-s, -t, -one)][face],
                    axis=-1)


def environment(size):
    """RGBA8 faces +X, -X, +Y, -Y, +Z, -Z: a sky darkening upwards with a sun, coloured bands at the horizon
    and a checkered ground."""
    faces = []
    sun = np.array([0.5, 0.6, -0.62]) / np.linalg.norm([0.5, 0.6, -0.62])
    for face in range(6):
        d = face_directions(face, size)
        d = d / np.linalg.norm(d, axis=-1, keepdims=True)
        up = d[..., 1]
        sky = np.stack([0.35 - 0.25 * up, 0.55 - 0.2 * up, 0.95 - 0.1 * up], axis=-1)
        sky += np.clip(np.sum(d * sun, axis=-1) - 0.96, 0, 1)[..., None] * 25
        azimuth = np.arctan2(d[..., 2], d[..., 0])
        band = np.stack([0.5 + 0.5 * np.sin(azimuth * 3), 0.5 + 0.5 * np.sin(azimuth * 3 + 2),
                         0.5 + 0.5 * np.sin(azimuth * 3 + 4)], axis=-1)
        ground_uv = d[..., [0, 2]] / np.minimum(up, -1e-3)[..., None]
        checks = (np.floor(ground_uv[..., 0] * 2) + np.floor(ground_uv[..., 1] * 2)) % 2
        ground = np.stack([0.3 + 0.3 * checks, 0.25 + 0.2 * checks, 0.15 + 0.1 * checks], axis=-1)
        colour = np.where((up > 0.12)[..., None], sky, np.where((up > -0.02)[..., None], band, ground))
        texels = np.empty((size, size, 4), np.uint8)
        texels[..., :3] = np.clip(colour * 255, 0, 255).astype(np.uint8)
        texels[..., 3] = 255
        faces.append(texels)
    return np.stack(faces)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    prog = library_program(ctx, "environment_mapped")
    positions, indices = uv_sphere(32, 48)
    model = np.identity(4)
    prog["mvp"].write(column_major(perspective(40.0, 1.0, 0.5, 10.0) @ look_at(EYE, (0, 0, 0)) @ model))
    prog["model"].write(column_major(model))
    prog["normal_matrix"].write(column_major(np.identity(3)))
    prog["eye_pos"].value = tuple(EYE)
    prog["base_color"].value = (0.08, 0.06, 0.05)
    prog["fresnel0"].value = 0.6
    cube = ctx.texture_cube((FACE, FACE), 4, environment(FACE).tobytes())
    cube.build_mipmaps()
    cube.use(0)
    prog["environment"].value = 0
    rows = np.hstack([positions, positions]).astype("f4")
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "3f 3f", "in_pos", "in_normal")],
                     index_buffer=ctx.buffer(indices.astype("u4").tobytes())).render()
    return fbo
