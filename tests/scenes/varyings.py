"""flat, smooth and noperspective varyings side by side, with clipping.

A 144x64 framebuffer split by ctx.viewport into three 48x64 panels. Each
panel draws the same perspective geometry: a long floor quad receding from
just in front of the eye (clipped at the near plane), a tilted triangle
poking out of the panel's left and top sides (clipped at x = -w and y = +w),
and a thin triangle with one vertex behind the eye (w < 0). The vertex
shader writes the same per-vertex colour into three varyings:

    v_smooth  (smooth: perspective-correct),
    v_flat    (flat: the provoking = last vertex of each triangle; after
               clipping, still the original triangle's last vertex),
    v_noper   (noperspective: linear in window space; the clipper
               recomputes its t in screen space for new vertices),

and a `panel` uniform (int) picks which one the fragment shader outputs: left
smooth, middle flat, right noperspective. The varyings carry a stripe pattern
(fract of a scaled coordinate) so the interpolation mode shows clearly.
"""
import moderngl
import numpy as np

from pipeline.glsl import flat, noperspective
from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.tools.scene import program_pair
from pipeline.transforms import column_major, perspective

from _scene_helpers import framebuffer

SIZE = (144, 64)
BACKGROUND = (0, 0, 0, 0)


def var_vertex(in_pos: vec3, in_color: vec3, *, mvp: mat4) -> {
        "v_smooth": vec3, "v_flat": flat(vec3), "v_noper": noperspective(vec3)}:
    gl_Position = mvp * vec4(in_pos, 1.0)
    v_smooth = in_color
    v_flat = in_color
    v_noper = in_color
    return gl_Position, v_smooth, v_flat, v_noper


def stripes(c: vec3) -> vec4:
    return vec4(fract(c.x * 6.0), c.y, fract(c.z * 3.0), 1.0)


def var_fragment(v_smooth: vec3, v_flat: vec3, v_noper: vec3, *, panel: int) -> vec4:
    if panel == 0:
        return stripes(v_smooth)
    if panel == 1:
        return stripes(v_flat)
    return stripes(v_noper)


VAR_VERT = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec3 in_color;
smooth out vec3 v_smooth;
flat out vec3 v_flat;
noperspective out vec3 v_noper;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_smooth = in_color;
    v_flat = in_color;
    v_noper = in_color;
}
"""

VAR_FRAG = """
#version 330
uniform int panel;
smooth in vec3 v_smooth;
flat in vec3 v_flat;
noperspective in vec3 v_noper;
out vec4 f_color;
vec4 stripes(vec3 c) { return vec4(fract(c.x * 6.0), c.y, fract(c.z * 3.0), 1.0); }
void main() {
    if (panel == 0) f_color = stripes(v_smooth);
    else if (panel == 1) f_color = stripes(v_flat);
    else f_color = stripes(v_noper);
}
"""


def render(ctx):
    rows = [
        # floor quad y = -1, from z = -0.2 (nearer than the near plane, 0.5) to z = -30, colour (u, shade, v)
        (-2.0, -1.0, -0.2, 0.0, 0.2, 0.0), (2.0, -1.0, -0.2, 1.0, 0.5, 0.0), (2.0, -1.0, -30.0, 1.0, 0.9, 1.0),
        (-2.0, -1.0, -0.2, 0.0, 0.2, 0.0), (2.0, -1.0, -30.0, 1.0, 0.9, 1.0), (-2.0, -1.0, -30.0, 0.0, 0.6, 1.0),
        # a thin triangle from behind the eye (w < 0) to the right, in front: noperspective values on its
        # near-plane vertices come from a screen-space t through a w < 0 vertex (extrapolated, as in GL)
        (1.2, 0.3, 1.5, 1.0, 0.0, 0.0), (1.5, 0.2, -6.0, 0.0, 1.0, 0.0), (1.3, 0.6, -6.0, 0.0, 0.0, 1.0),
        # a tilted triangle leaving the panel on the left and at the top
        (-4.0, 0.5, -3.0, 0.0, 1.0, 0.2), (1.0, -0.5, -8.0, 1.0, 0.3, 0.9), (-0.5, 4.0, -5.0, 0.4, 0.0, 0.5),
    ]
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(var_vertex, var_fragment), glsl=(VAR_VERT, VAR_FRAG))
    prog["mvp"].write(column_major(perspective(70.0, 48 / 64, 0.5, 50.0)))
    vbo = ctx.buffer(np.array(rows, dtype="f4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")])
    for panel in range(3):
        ctx.viewport = (48 * panel, 0, 48, 64)
        prog["panel"] = panel
        vao.render(moderngl.TRIANGLES)
    return fbo
