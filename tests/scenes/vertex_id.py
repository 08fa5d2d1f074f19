"""gl_VertexID and gl_InstanceID: colours computed from the built-ins alone, in a non-indexed draw with
`first` (gl_VertexID counts from first) and an indexed strip (gl_VertexID is the index), two instances."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import COLOUR_FRAG, colour_fragment

SIZE = (96, 64)


def id_vertex(in_pos: vec2, gl_VertexID: int, gl_InstanceID: int) -> {"v_color": vec3}:
    shift = vec2(float(gl_InstanceID) * 0.9, 0.0)
    color = vec3(fract(float(gl_VertexID) * 0.37), float(gl_InstanceID) * 0.5 + 0.25, float(gl_VertexID % 3) * 0.4)
    return vec4(in_pos + shift, 0.0, 1.0), color


VERTEX = """#version 330
in vec2 in_pos;
out vec3 v_color;
void main() {
    vec2 shift = vec2(float(gl_InstanceID) * 0.9, 0.0);
    v_color = vec3(fract(float(gl_VertexID) * 0.37), float(gl_InstanceID) * 0.5 + 0.25, float(gl_VertexID % 3) * 0.4);
    gl_Position = vec4(in_pos + shift, 0.0, 1.0);
}
"""


def render(ctx):
    prog = program_pair(ctx, python=(id_vertex, colour_fragment), glsl=(VERTEX, COLOUR_FRAG))
    fbo = ctx.simple_framebuffer(SIZE)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    rng = np.random.default_rng(4)
    points = np.concatenate([rng.uniform(-0.95, -0.05, (24, 1)), rng.uniform(-0.95, 0.95, (24, 1))], 1).astype("f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(points.tobytes()), "2f", "in_pos")])
    vao.render(moderngl.TRIANGLES, vertices=9, first=6, instances=2)
    ibo = ctx.buffer(np.array([20, 3, 17, 8, 11, 2, 23], "i4").tobytes())
    indexed = ctx.vertex_array(prog, [(ctx.buffer(points.tobytes()), "2f", "in_pos")], index_buffer=ibo)
    indexed.render(moderngl.TRIANGLE_STRIP, instances=2)
    return fbo
