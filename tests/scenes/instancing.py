"""Instancing: a per-instance attribute ('/i') and gl_InstanceID.

96x96. One small indexed mesh (a 5-triangle "house" with a colour per
vertex) drawn as 24 instances by a single render(instances=24) call:

* `in_offset` (2f, per instance, from its own buffer with format '2f /i')
  places each instance on a 6x4 grid;
* `in_tint` (3f /i, in an interleaved per-instance buffer with padding, '3f 4x /i')
  tints it;
* gl_InstanceID scales it (0.55 + 0.02 * id) and rotates the vertex colours
  (mix towards the tint by id / 23).

A second VAO over the same mesh and index buffer, with its per-instance
offsets shifted up by 0.2, renders 3 instances of one indexed triangle picked
by first=6, vertices=3 (the roof's base triangle), over the houses of the
bottom row: `first` with instancing.
"""
import moderngl
import numpy as np

from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.tools.scene import program_pair

from _scene_helpers import COLOUR_FRAG, colour_fragment, framebuffer

SIZE = (96, 96)
BACKGROUND = (0, 0, 0, 0)


def inst_vertex(in_pos: vec2, in_color: vec3, in_offset: vec2, in_tint: vec3,
                gl_InstanceID: int) -> {"v_color": vec3}:
    scale = 0.55 + 0.02 * float(gl_InstanceID)
    gl_Position = vec4(in_pos * scale + in_offset, 0.0, 1.0)
    v_color = mix(in_color, in_tint, float(gl_InstanceID) / 23.0)
    return gl_Position, v_color


INST_VERT = """
#version 330
in vec2 in_pos;
in vec3 in_color;
in vec2 in_offset;
in vec3 in_tint;
out vec3 v_color;
void main() {
    float scale = 0.55 + 0.02 * float(gl_InstanceID);
    gl_Position = vec4(in_pos * scale + in_offset, 0.0, 1.0);
    v_color = mix(in_color, in_tint, float(gl_InstanceID) / 23.0);
}
"""


def render(ctx):
    # the house: a square body (4 vertices) and a roof, in a 0.3-unit box around the origin
    mesh = np.array([
        (-0.12, -0.15, 1.0, 0.3, 0.2), (0.12, -0.15, 0.9, 0.8, 0.1), (0.12, 0.05, 0.2, 0.9, 0.3),
        (-0.12, 0.05, 0.1, 0.4, 1.0), (0.0, 0.17, 1.0, 1.0, 1.0), (-0.16, 0.04, 0.6, 0.1, 0.6),
        (0.16, 0.04, 0.2, 0.6, 0.6),
    ], dtype="f4")
    indices = np.array([0, 1, 2, 0, 2, 3, 5, 6, 4, 3, 2, 4, 0, 3, 5], dtype="u4")
    offsets = np.array([(-0.8 + 0.32 * (i % 6), -0.75 + 0.5 * (i // 6)) for i in range(24)], dtype="f4")
    tints = np.zeros(24, dtype=[("tint", "f4", 3), ("pad", "f4")])
    tints["tint"] = [(0.5 + 0.5 * np.cos(i), 0.5 + 0.5 * np.sin(i), (i % 5) / 4) for i in range(24)]

    prog = program_pair(ctx, python=(inst_vertex, colour_fragment), glsl=(INST_VERT, COLOUR_FRAG))
    vao = ctx.vertex_array(prog, [
        (ctx.buffer(mesh.tobytes()), "2f 3f", "in_pos", "in_color"),
        (ctx.buffer(offsets.tobytes()), "2f /i", "in_offset"),
        (ctx.buffer(tints.tobytes()), "3f 4x /i", "in_tint"),
    ], index_buffer=ctx.buffer(indices.tobytes()))

    fbo = framebuffer(ctx, SIZE)
    vao.render(moderngl.TRIANGLES, instances=24)
    vao2 = ctx.vertex_array(prog, [
        (ctx.buffer(mesh.tobytes()), "2f 3f", "in_pos", "in_color"),
        (ctx.buffer((offsets + np.array([0.0, 0.2], dtype="f4")).tobytes()), "2f /i", "in_offset"),
        (ctx.buffer(tints.tobytes()), "3f 4x /i", "in_tint"),
    ], index_buffer=ctx.buffer(indices.tobytes()))
    vao2.render(moderngl.TRIANGLES, vertices=3, first=6, instances=3)
    return fbo
