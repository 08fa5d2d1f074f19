"""The library's `shadow_mapped` shader, as the course's shadow-mapping technique goes: two boxes and a ball
on a floor, lit by a directional light. Pass 1 draws them from the light (an orthographic view) into a
256x256 depth texture, the framebuffer's only attachment, with the `depth_only` shader. Pass 2 draws them
from the camera; each fragment compares its depth in the light's view with the map through a
sampler2DShadow ('<=', LINEAR), four lookups one texel apart averaged (percentage-closer filtering), minus a
depth bias against shadow acne. 160x120, depth test, back-face culling."""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer, uv_sphere

SIZE = (160, 120)
EYE = np.array([3.5, 3.0, 4.5])
LIGHT_DIR = np.array([-0.6, 1.0, -0.45]) / np.linalg.norm([-0.6, 1.0, -0.45])   # towards the light
SHADOW_MAP = 256


def orthographic(half_width, half_height, near, far):
    return np.array([[1 / half_width, 0, 0, 0], [0, 1 / half_height, 0, 0],
                     [0, 0, -2 / (far - near), -(far + near) / (far - near)], [0, 0, 0, 1]])


# clip space [-1, 1] to the shadow map's [0, 1] (texture coordinates and depth)
BIAS = np.array([[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1]])


def box(centre, half, colour):
    """Rows (position, normal, colour) of a box's 12 triangles, counter-clockwise outside."""
    rows = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            u, v = np.roll(np.eye(3), 1, axis=0)[axis], np.roll(np.eye(3), 2, axis=0)[axis]
            if sign > 0:                         # u x v = normal: counter-clockwise seen from outside
                u, v = v, u
            corners = [centre + half * (normal + a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            for i in (0, 1, 2, 0, 2, 3):
                rows.append(np.concatenate([corners[i], normal, colour]))
    return rows


def ball(centre, radius, colour):
    positions, indices = uv_sphere(16, 24)
    return [np.concatenate([centre + radius * positions[i], positions[i], colour]) for i in indices]


def scene_rows():
    floor = box(np.array([0.0, -0.1, 0.0]), np.array([3.0, 0.1, 3.0]), np.array([0.8, 0.8, 0.75]))
    boxes = box(np.array([-0.6, 0.5, -0.4]), np.array([0.5, 0.5, 0.5]), np.array([0.85, 0.35, 0.25])) + \
        box(np.array([0.9, 0.3, 0.6]), np.array([0.3, 0.3, 0.6]), np.array([0.3, 0.55, 0.85]))
    return np.array(floor + boxes + ball(np.array([0.2, 1.5, 1.3]), 0.35, np.array([0.9, 0.8, 0.3])), "f4")


def render(ctx):
    rows = scene_rows()
    light_view = orthographic(3.5, 3.5, 0.5, 12.0) @ look_at(LIGHT_DIR * 6.0, (0, 0, 0))
    # pass 1: depth from the light
    shadow_map = ctx.depth_texture((SHADOW_MAP, SHADOW_MAP))
    depth_pass = ctx.framebuffer(depth_attachment=shadow_map)
    depth_pass.use()
    depth_pass.clear(depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    depth_only = library_program(ctx, "depth_only")
    depth_only["mvp"].write(column_major(light_view))
    buffer = ctx.buffer(rows.tobytes())
    ctx.vertex_array(depth_only, [(buffer, "3f 24x", "in_pos")]).render()
    # pass 2: the camera's view, shadowed
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.55, 0.7, 0.9, 1.0),
                      enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    prog = library_program(ctx, "shadow_mapped")
    prog["mvp"].write(column_major(perspective(45.0, SIZE[0] / SIZE[1], 0.5, 20.0) @ look_at(EYE, (0, 0.4, 0))))
    prog["light_texture_mvp"].write(column_major(BIAS @ light_view))
    prog["light_dir"].value = tuple(LIGHT_DIR)
    prog["depth_bias"].value = 0.006
    prog["ambient"].value = 0.3
    shadow_map.use(0)
    prog["shadow_map"].value = 0
    ctx.vertex_array(prog, [(buffer, "3f 3f 3f", "in_pos", "in_normal", "in_color")]).render()
    return fbo
