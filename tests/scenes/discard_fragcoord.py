"""gl_FragCoord, discard() and gl_FrontFacing in a fragment shader.

112x84, perspective, depth test on, culling off. A twisted ribbon (an
indexed strip of quads turning half a revolution) shows its front and its
back; behind it, a plain wall. The fragment shader

* discards the fragment on a lattice of gl_FragCoord.xy (every pixel whose
  (floor(x) + 2 floor(y)) mod 5 == 0) and wherever the ribbon's u
  coordinate falls in a band: discarded fragments write neither colour nor
  depth, so the wall shows through the holes;
* colours front faces from the varying and back faces from gl_FragCoord.z
  (window depth, as fract(16 z) bands)
  and gl_FragCoord.w (1/w_clip), plus a gradient of
  gl_FragCoord.x / 112 (pixel centres: x + 0.5).
"""
import moderngl
import numpy as np

from pipeline.glsl import discard
from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.tools.scene import program_pair
from pipeline.transforms import column_major, perspective

from _scene_helpers import UV_VERT, color_program, draw_coloured, framebuffer, uv_vertex

SIZE = (112, 84)
BACKGROUND = (0, 0, 0, 0)


def ribbon_fragment(v_uv: vec2, gl_FragCoord: vec4, gl_FrontFacing: bool) -> vec4:
    lattice = mod(floor(gl_FragCoord.x) + 2.0 * floor(gl_FragCoord.y), 5.0)
    if lattice == 0.0:
        discard()
    if v_uv.x > 0.55 and v_uv.x < 0.65:
        discard()
    if gl_FrontFacing:
        return vec4(v_uv.x, v_uv.y, gl_FragCoord.x / 112.0, 1.0)
    return vec4(fract(gl_FragCoord.z * 16.0), gl_FragCoord.w * 2.5, 1.0 - gl_FragCoord.x / 112.0, 1.0)


RIBBON_FRAG = """
#version 330
in vec2 v_uv;
out vec4 f_color;
void main() {
    float lattice = mod(floor(gl_FragCoord.x) + 2.0 * floor(gl_FragCoord.y), 5.0);
    if (lattice == 0.0) discard;
    if (v_uv.x > 0.55 && v_uv.x < 0.65) discard;
    if (gl_FrontFacing)
        f_color = vec4(v_uv.x, v_uv.y, gl_FragCoord.x / 112.0, 1.0);
    else
        f_color = vec4(fract(gl_FragCoord.z * 16.0), gl_FragCoord.w * 2.5, 1.0 - gl_FragCoord.x / 112.0, 1.0);
}
"""


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
    ctx.disable(moderngl.CULL_FACE)
    mvp = perspective(55.0, SIZE[0] / SIZE[1], 0.5, 20.0)

    # the ribbon: 24 segments along x in [-2.2, 2.2], width 1.4, twisting 180 degrees about x, at z = -4
    n = 24
    rows = []
    for i in range(n + 1):
        u = i / n
        a = np.pi * u + 0.3
        x = -2.2 + 4.4 * u
        for s in (-1.0, 1.0):
            rows.append((x, 0.7 * s * np.cos(a), -4.0 + 0.7 * s * np.sin(a), u, 0.5 + 0.5 * s))
    indices = []
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3
        indices += [a, c, b, b, c, d]
    prog = program_pair(ctx, python=(uv_vertex, ribbon_fragment), glsl=(UV_VERT, RIBBON_FRAG))
    prog["mvp"].write(column_major(mvp))
    vbo = ctx.buffer(np.array(rows, dtype="f4").tobytes())
    ibo = ctx.buffer(np.array(indices, dtype="u4").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 2f", "in_pos", "in_uv")], index_buffer=ibo).render(moderngl.TRIANGLES)

    # the wall behind, drawn afterwards: it fills the holes (depth test against what the ribbon wrote)
    wall = np.array([(-4, -3, -7, 0.2, 0.2, 0.3), (4, -3, -7, 0.3, 0.2, 0.2), (4, 3, -7, 0.2, 0.3, 0.2),
                     (-4, -3, -7, 0.2, 0.2, 0.3), (4, 3, -7, 0.2, 0.3, 0.2), (-4, 3, -7, 0.3, 0.3, 0.3)],
                    dtype="f4")
    draw_coloured(ctx, color_program(ctx, mvp), wall)
    return fbo
