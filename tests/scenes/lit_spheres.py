"""The library's `lit` shader (per-pixel Blinn-Phong): nine spheres under one light.

128x96, perspective, depth test and back-face culling. A 3x3 grid of UV
spheres (indexed, 16 rings x 24 segments, smooth normals), each with its own
colour, size (scaled non-uniformly for two of them, so normal_matrix is not
just the model matrix) and shininess (3.3 to 250, non-integer), lit by a
directional light with an ambient term. Uniforms: mvp, model, normal_matrix (mat3, inverse
transpose), light_dir, eye_pos, ambient, shininess.

The specular term uses pow(), whose llvmpipe implementation is a polynomial
exp2(log2(x) * y) (lp_bld_arit.c), not yet ported bit for bit to the
emulator: this scene is byte-exact all the same, but the same scene at
512x384 has one highlight pixel 1 LSB apart (reported to the lead).
"""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer, uv_sphere

SIZE = (128, 96)
BACKGROUND = (0, 0, 0, 0)
EYE = np.array([0.0, 1.2, 7.5])


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST | moderngl.CULL_FACE)

    prog = library_program(ctx, "lit")
    light = np.array([-0.5, 0.8, 0.6])
    prog["light_dir"].value = tuple(light / np.linalg.norm(light))
    prog["eye_pos"].value = tuple(EYE)
    prog["ambient"].value = 0.18
    view_proj = perspective(40.0, SIZE[0] / SIZE[1], 1.0, 30.0) @ look_at(EYE, (0.0, 0.0, 0.0))

    pos, idx = uv_sphere(16, 24)  # position = normal
    ibo = ctx.buffer(idx.astype("u4").tobytes())
    colours = [(0.9, 0.2, 0.2), (0.2, 0.8, 0.3), (0.25, 0.4, 0.95), (0.9, 0.75, 0.2), (0.8, 0.3, 0.8),
               (0.2, 0.8, 0.8), (0.95, 0.55, 0.25), (0.6, 0.6, 0.6), (0.5, 0.9, 0.4)]
    for k in range(9):
        row, col = divmod(k, 3)
        scale = np.diag([0.8, 0.8, 0.8, 1.0])
        if k == 4:
            scale = np.diag([1.1, 0.6, 0.8, 1.0])  # non-uniform: normal_matrix != model
        if k == 6:
            scale = np.diag([0.5, 1.0, 0.5, 1.0])
        model = np.identity(4)
        model[:3, 3] = (-2.2 + 2.2 * col, 1.6 - 1.8 * row, -0.6 * row)
        model = model @ scale
        normal_matrix = np.linalg.inv(model[:3, :3]).T
        data = np.hstack([pos, pos, np.tile(colours[k], (len(pos), 1))]).astype("f4")
        vbo = ctx.buffer(data.tobytes())
        prog["mvp"].write(column_major(view_proj @ model))
        prog["model"].write(column_major(model))
        prog["normal_matrix"].write(column_major(normal_matrix))
        prog["shininess"].value = [3.3, 7.7, 13.1, 21.9, 33.3, 47.5, 70.2, 111.0, 250.0][k]
        ctx.vertex_array(prog, [(vbo, "3f 3f 3f", "in_pos", "in_normal", "in_color")],
                         index_buffer=ibo).render(moderngl.TRIANGLES)
    return fbo
