"""Shared edges and vertices of dense indexed meshes.

Two meshes in a 128x96 framebuffer, no depth test:

* a 48x36-quad grid whose inner vertices are jittered (seeded), so the shared
  edges run at every slope; drawn with a *flat* colour per triangle (the
  provoking = last vertex's colour), so a pixel owned by the wrong one of two
  neighbouring triangles shows as a wrong colour, and a pixel covered by none
  (a crack) shows the background;
* a dense UV sphere (30 rings x 48 segments, vertices converging at the
  poles) on top, drawn with the library `color` shader (smooth colours).

The fill rule must give every pixel centre to exactly one triangle of a mesh.
"""
import moderngl
import numpy as np

from pipeline.dialect import flat
from pipeline.glsl import *  # the shader dialect (shadows abs, min, max, round, pow: CPU code uses numpy)
from pipeline.scene import library_program, program_pair

SIZE = (128, 96)
BACKGROUND = (0, 0, 0, 0)


def flat_vertex(in_pos: vec2, in_color: vec3) -> {"v_color": flat(vec3)}:
    gl_Position = vec4(in_pos, 0.0, 1.0)
    v_color = in_color
    return gl_Position, v_color


def flat_fragment(v_color: vec3) -> vec4:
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


def grid(nx, ny, rng):
    xs = np.linspace(-0.97, 0.97, nx + 1)
    ys = np.linspace(-0.95, 0.95, ny + 1)
    gx, gy = np.meshgrid(xs, ys)
    jitter = rng.uniform(-0.35, 0.35, size=(2,) + gx.shape) * np.array([xs[1] - xs[0], ys[1] - ys[0]])[:, None, None]
    jitter[:, 0, :] = jitter[:, -1, :] = jitter[:, :, 0] = jitter[:, :, -1] = 0.0  # keep the border straight
    pos = np.stack([gx + jitter[0], gy + jitter[1]], axis=-1).reshape(-1, 2)
    indices = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            b, c, d = a + 1, a + nx + 1, a + nx + 2
            # alternate the diagonal so edges of both orientations meet
            indices += [a, b, d, a, d, c] if (i + j) % 2 else [a, b, c, b, d, c]
    return pos, np.array(indices)


def sphere(rings, segments, centre, radius, aspect):
    pos, col = [], []
    for i in range(rings + 1):
        theta = np.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * np.pi * j / segments
            p = np.array([np.sin(theta) * np.cos(phi), np.cos(theta), np.sin(theta) * np.sin(phi)])
            # tilt it so the pole is visible, then orthographic projection, z into [-1, 1]
            t = np.radians(50)
            q = np.array([p[0], p[1] * np.cos(t) - p[2] * np.sin(t), p[1] * np.sin(t) + p[2] * np.cos(t)])
            pos.append((centre[0] + radius * q[0] / aspect, centre[1] + radius * q[1], 0.5 * q[2]))
            col.append(0.5 + 0.5 * p)
    indices = []
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            indices += [a, a + 1, b, a + 1, b + 1, b]
    return np.array(pos), np.array(col), np.array(indices)


def render(ctx):
    rng = np.random.default_rng(1234)
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(SIZE)])
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)

    # 1. the jittered grid, flat colours
    pos, indices = grid(48, 36, rng)
    colours = rng.uniform(0.15, 1.0, size=(len(pos), 3))
    prog = program_pair(ctx, python=(flat_vertex, flat_fragment), glsl=(FLAT_VERT, FLAT_FRAG))
    vbo = ctx.buffer(np.hstack([pos, colours]).astype("f4").tobytes())
    ibo = ctx.buffer(indices.astype("u4").tobytes())
    ctx.vertex_array(prog, [(vbo, "2f 3f", "in_pos", "in_color")], index_buffer=ibo).render(moderngl.TRIANGLES)

    # 2. the dense sphere, smooth colours, 16-bit indices
    pos, col, indices = sphere(30, 48, (0.25, -0.05), 0.8, SIZE[0] / SIZE[1])
    prog = library_program(ctx, "color")
    prog["mvp"].write(np.identity(4, dtype="f4").tobytes())
    vbo = ctx.buffer(np.hstack([pos, col]).astype("f4").tobytes())
    ibo = ctx.buffer(indices.astype("u2").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=ibo,
                     index_element_size=2).render(moderngl.TRIANGLES)
    return fbo
