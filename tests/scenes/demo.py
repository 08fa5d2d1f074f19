"""The README demo: four interpenetrating cubes and a sphere in perspective.

256x192, depth test and back-face culling on, drawn with the library's `color`
shader (per-vertex colour, smoothly interpolated). The "lighting" is baked into
the vertex colours on the CPU: every vertex's colour is its object's colour
times a Lambert term of its normal against a fixed light, plus an ambient term,
so the scene looks lit while the shader stays the simple one.

Everything is indexed (cube faces share their corners per face, the sphere
shares vertices across the whole mesh), so shared edges are exercised too.
"""
import moderngl
import numpy as np

from pipeline.transforms import look_at, perspective

from _scene_helpers import color_program, draw_coloured, framebuffer, uv_sphere

SIZE = (256, 192)
BACKGROUND = (20, 24, 38, 255)  # the clear colour below, as bytes
LIGHT = np.array([0.45, 0.8, 0.4]) / np.linalg.norm([0.45, 0.8, 0.4])


def rotation(axis, degrees):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    x, y, z = axis
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    r = np.identity(4)
    r[:3, :3] = [[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                 [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                 [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]]
    return r


def cube():
    """Unit cube [-1, 1]^3: 24 vertices (4 per face, with the face normal), 36 indices, CCW outside."""
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(n, u)  # (u, v, n) right-handed, so u -> v is CCW seen from outside
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append(n + a * u + b * v)
                normals.append(n)
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return np.array(positions), np.array(normals), np.array(indices)


def sphere():
    """Unit UV sphere (14 rings, 24 segments), indexed, CCW outside; normals = positions."""
    positions, indices = uv_sphere(14, 24)
    return positions, positions.copy(), indices


def shaded(normals, model, colour):
    """Baked lighting: ambient + Lambert, with the normals turned by the model matrix."""
    n = normals @ model[:3, :3].T
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    lambert = np.clip(n @ LIGHT, 0.0, 1.0)
    return np.clip(np.asarray(colour) * (0.25 + 0.75 * lambert[:, None]), 0.0, 1.0)


def render(ctx):
    view_proj = perspective(45.0, SIZE[0] / SIZE[1], 0.5, 30.0) @ look_at((4.5, 3.5, 7.0), (0.0, 0.3, 0.0))
    prog = color_program(ctx, view_proj)
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(20 / 255, 24 / 255, 38 / 255, 1.0),
                      enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)

    objects = [  # (mesh, model matrix, colour)
        (cube(), rotation((0, 1, 0), 20) @ np.diag([1.1, 1.1, 1.1, 1.0]), (0.95, 0.35, 0.25)),
        (cube(), np.array([[1, 0, 0, 1.2], [0, 1, 0, 0.6], [0, 0, 1, 0.3], [0, 0, 0, 1]])
         @ rotation((1, 1, 0), 35) @ np.diag([0.8, 0.8, 0.8, 1.0]), (0.3, 0.85, 0.35)),
        (cube(), np.array([[1, 0, 0, -1.4], [0, 1, 0, 0.2], [0, 0, 1, 0.9], [0, 0, 0, 1]])
         @ rotation((0.3, 1, 0.5), -25) @ np.diag([0.7, 1.3, 0.7, 1.0]), (0.3, 0.5, 0.95)),
        (cube(), np.array([[1, 0, 0, 0], [0, 1, 0, -1.35], [0, 0, 1, 0], [0, 0, 0, 1]])
         @ np.diag([3.2, 0.25, 3.2, 1.0]), (0.8, 0.8, 0.75)),  # a flat slab the others stand in
        (sphere(), np.array([[1, 0, 0, 0.2], [0, 1, 0, 1.0], [0, 0, 1, 1.3], [0, 0, 0, 1]])
         @ np.diag([0.9, 0.9, 0.9, 1.0]), (0.95, 0.8, 0.2)),
    ]
    for (positions, normals, indices), model, colour in objects:
        world = positions @ model[:3, :3].T + model[:3, 3]
        draw_coloured(ctx, prog, np.hstack([world, shaded(normals, model, colour)]), indices)
    return fbo
