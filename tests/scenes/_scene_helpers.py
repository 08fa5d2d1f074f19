"""What several scenes share: the framebuffer set-up, the library `color` program and its "3f 3f" draws,
a unit UV sphere, and three shaders (a flat-coloured 2D pass-through, a colour pass-through fragment
shader, a vertex shader passing a uv on under an mvp).

Not a scene: the leading underscore keeps it out of the conformance test and `compare --all`. A scene
imports it as a module beside it (`from _scene_helpers import ...`): load_scene puts the scene's folder
first on the import path while the scene loads.

The shaders here have this file as their own, so the pipeline takes every plain function of it for a
shader helper (rewritten for Numba, compiled only if a shader calls it); the CPU code here uses numpy,
never the dialect's abs, min, max, round or pow, which the star import shadows.
"""
import moderngl
import numpy as np

from pipeline.glsl import flat
from pipeline.glsl import *  # the shader dialect
from pipeline.tools.scene import library_program, program_pair
from pipeline.transforms import column_major


# ---------------------------------------------------------------- state

def framebuffer(ctx, size, depth_buffer=False, clear=(0.0, 0.0, 0.0, 0.0), enable=0):
    """A framebuffer of one colour renderbuffer (and a depth renderbuffer with depth_buffer=True), bound,
    cleared to `clear` (depth 1.0), then ctx.enable(enable) if flags are given."""
    colour = ctx.renderbuffer(size)
    depth = ctx.depth_renderbuffer(size) if depth_buffer else None
    fbo = ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)
    fbo.use()
    fbo.clear(*clear, depth=1.0)
    if enable:
        ctx.enable(enable)
    return fbo


# Two triangles covering the viewport: `in_pos` rows ("2f")
FULL_SCREEN = np.array([(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)], "f4")


def draw_full_screen(ctx, prog):
    """prog (its position attribute `in_pos: vec2`) over the whole viewport."""
    ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")]).render()


# ---------------------------------------------------------------- the library `color` shader

def color_program(ctx, mvp=np.identity(4)):
    """The library `color` program (in_pos vec3, in_color vec3) with its mvp uniform set to the row-major
    matrix `mvp` (the identity unless given)."""
    prog = library_program(ctx, "color")
    prog["mvp"].write(column_major(mvp))
    return prog


def draw_coloured(ctx, prog, rows, indices=None, index_size=4, mode=moderngl.TRIANGLES):
    """One draw through prog of vertex rows (x, y, z, r, g, b), as float32; with `indices`, indexed, the
    index buffer of `index_size`-byte unsigned integers."""
    vbo = ctx.buffer(np.asarray(rows, dtype="f4").tobytes())
    if indices is None:
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")])
    else:
        ibo = ctx.buffer(np.asarray(indices).astype(f"u{index_size}").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=ibo,
                               index_element_size=index_size)
    vao.render(mode)


# ---------------------------------------------------------------- meshes

def uv_sphere(rings, segments):
    """Unit UV sphere, indexed, CCW outside: (positions (float64, = normals), indices)."""
    positions = []
    for i in range(rings + 1):
        theta = np.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * np.pi * j / segments
            positions.append((np.sin(theta) * np.cos(phi), np.cos(theta), -np.sin(theta) * np.sin(phi)))
    indices = []
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            indices += [a, b, a + 1, a + 1, b, b + 1]
    return np.array(positions), np.array(indices)


# ---------------------------------------------------------------- shaders

def flat_vertex(in_pos: vec2, in_color: vec3) -> {"v_color": flat(vec3)}:
    gl_Position = vec4(in_pos, 0.0, 1.0)
    v_color = in_color
    return gl_Position, v_color


def colour_fragment(v_color: vec3) -> vec4:
    return vec4(v_color, 1.0)


FLAT_VERT = """
#version 330
in vec2 in_pos;
in vec3 in_color;
flat out vec3 v_color;
void main() { gl_Position = vec4(in_pos, 0.0, 1.0); v_color = in_color; }
"""

FLAT_FRAG = """
#version 330
flat in vec3 v_color;
out vec4 f_color;
void main() { f_color = vec4(v_color, 1.0); }
"""

COLOUR_FRAG = """
#version 330
in vec3 v_color;
out vec4 f_color;
void main() { f_color = vec4(v_color, 1.0); }
"""


def flat_program(ctx):
    """2D positions (in_pos vec2) straight to clip space, a flat colour per triangle (in_color vec3, the
    provoking = last vertex's)."""
    return program_pair(ctx, python=(flat_vertex, colour_fragment), glsl=(FLAT_VERT, FLAT_FRAG))


def uv_vertex(in_pos: vec3, in_uv: vec2, *, mvp: mat4) -> {"v_uv": vec2}:
    gl_Position = mvp * vec4(in_pos, 1.0)
    v_uv = in_uv
    return gl_Position, v_uv


UV_VERT = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec2 in_uv;
out vec2 v_uv;
void main() { gl_Position = mvp * vec4(in_pos, 1.0); v_uv = in_uv; }
"""
