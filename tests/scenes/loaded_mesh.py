"""A mesh loaded from a file (pipeline.mesh.load, through trimesh) drawn with the library's `lit` shader.

meshes/wavy_torus.obj: a torus of 960 vertices and 1,920 triangles, rippled along its axis, with its
normals (`vn` lines) in the file. 160x120, perspective, depth test and back-face culling, one directional light; the
mesh is centred and scaled by Mesh.fitted, tilted towards the eye.
"""
from pathlib import Path

import moderngl
import numpy as np

import pipeline
from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer

SIZE = (160, 120)
BACKGROUND = (0, 0, 0, 0)
EYE = np.array([0.0, 0.4, 4.2])
MESH = Path(__file__).parent / "meshes" / "wavy_torus.obj"


def rotation_x(degrees):
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    r = np.identity(4)
    r[1:3, 1:3] = [[c, -s], [s, c]]
    return r


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    mesh = pipeline.mesh.load(MESH).fitted(2.4)
    prog = library_program(ctx, "lit")
    light = np.array([-0.4, 0.7, 0.6])
    prog["light_dir"].value = tuple(light / np.linalg.norm(light))
    prog["eye_pos"].value = tuple(EYE)
    prog["ambient"].value = 0.15
    prog["shininess"].value = 40.0
    model = rotation_x(-40.0)
    view_proj = perspective(45.0, SIZE[0] / SIZE[1], 1.0, 20.0) @ look_at(EYE, (0.0, 0.0, 0.0))
    prog["mvp"].write(column_major(view_proj @ model))
    prog["model"].write(column_major(model))
    prog["normal_matrix"].write(column_major(np.linalg.inv(model[:3, :3]).T))
    colour = np.tile((0.85, 0.55, 0.25), (len(mesh.positions), 1)).astype(np.float32)
    vbo = ctx.buffer(np.hstack([mesh.positions, mesh.normals, colour]).astype("f4").tobytes())
    ibo = ctx.buffer(mesh.indices.tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 3f 3f", "in_pos", "in_normal", "in_color")],
                     index_buffer=ibo).render(moderngl.TRIANGLES)
    return fbo
