"""ctx.wireframe (glPolygonMode GL_LINE) as llvmpipe's draw module draws unfilled triangles
(notes/llvmpipe-lines.md section 7): lists, strips and fans of random triangles, some through the clip planes
(the edges the clipper makes along a plane are not drawn), face culling on the float determinant, each edge a
line (v2, v0), (v0, v1), (v1, v2) of width 1 or 2 carrying its triangle's gl_FrontFacing and flat colour, and
polygon offset applied to the vertices, saturated, against filled coplanar triangles. One Python source:
OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 64)


def vertex(in_pos: vec4, in_color: vec3) -> {"v_color": vec3, "v_flat": flat(vec3)}:
    return in_pos, in_color, in_color


def fragment(v_color: vec3, v_flat: vec3, gl_FrontFacing: bool, gl_FragCoord: vec4) -> vec4:
    return vec4(v_color.r, v_flat.g, 1.0 if gl_FrontFacing else 0.25, gl_FragCoord.z)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(12)
    cases = [(moderngl.TRIANGLES, "back", 0, 1.0, (0.0, 0.0), moderngl.LAST_VERTEX_CONVENTION),
             (moderngl.TRIANGLE_STRIP, None, 0, 1.0, (0.0, 0.0), moderngl.FIRST_VERTEX_CONVENTION),
             (moderngl.TRIANGLE_FAN, "front", 0, 2.0, (0.0, 0.0), moderngl.LAST_VERTEX_CONVENTION),
             (moderngl.TRIANGLES, None, 1, 1.0, (2.0, 40.0), moderngl.LAST_VERTEX_CONVENTION),
             (moderngl.TRIANGLES, None, 1, 1.0, (-1.0, -3e6), moderngl.FIRST_VERTEX_CONVENTION),
             (moderngl.TRIANGLE_STRIP, "back", 0, 1.0, (0.0, 0.0), moderngl.LAST_VERTEX_CONVENTION)]
    for k, (mode, cull, coplanar, width, offset, convention) in enumerate(cases):
        ctx.viewport = (k % 3 * 32, k // 3 * 32, 32, 32)
        ctx.provoking_vertex = convention
        if cull:
            ctx.enable(moderngl.CULL_FACE)
            ctx.cull_face = cull
        n = 12
        position = np.concatenate([rng.uniform(-1.3, 1.3, (n, 2)), rng.uniform(-1.1, 1.1, (n, 1)),
                                   rng.uniform(0.6, 1.6, (n, 1))], axis=1)
        position[:, :3] *= position[:, 3:]
        rows = np.concatenate([position, rng.uniform(0.2, 1.0, (n, 3))], axis=1).astype("f4")
        vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f 3f", "in_pos", "in_color")])
        if coplanar:                          # the filled triangles first, their edges offset over them
            vao.render(mode)
        ctx.wireframe = True
        ctx.line_width = width
        ctx.polygon_offset = offset
        vao.render(mode)
        ctx.wireframe = False
        ctx.polygon_offset = (0.0, 0.0)
        ctx.line_width = 1.0
        ctx.disable(moderngl.CULL_FACE)
        ctx.cull_face = "back"
    ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
    return fbo
