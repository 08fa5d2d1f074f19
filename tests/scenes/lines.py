"""Lines as llvmpipe draws them (notes/llvmpipe-lines.md): LINES, LINE_STRIP and LINE_LOOP of every slope and
length, endpoints on pixel centres, edges and the 1/512 ties where llvmpipe's rounding (half away from zero)
differs from the triangles', widths from 1 to 10 (round(width) pixels across the minor axis), some through the
clip planes and with perspective w; smooth, noperspective and flat varyings, the flat ones under both
provoking-vertex conventions, and the depth test, in six viewports. The last shows the bits of
gl_FragCoord.z. One Python
source: OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 96)


def vertex(in_pos: vec4, in_color: vec3) -> {"v_color": vec3, "v_flat": flat(vec3), "v_linear": noperspective(float)}:
    return in_pos, in_color, in_color, in_color.g


def fragment(v_color: vec3, v_flat: vec3, v_linear: float, gl_FragCoord: vec4, *, show_bits: bool) -> vec4:
    if show_bits:
        bits = floatBitsToUint(gl_FragCoord.z)
        return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                    float(bits & 255)) / 255.0
    return vec4(v_color.r, v_linear, v_flat.b, gl_FragCoord.w * 0.5)


def _ends(rng, count):
    """Positions in clip space: ends anywhere (a few outside), many on pixel centres, edges and 1/512 ties."""
    xy = rng.uniform(-1.2, 1.2, (count, 2))
    grid = rng.random(count) < 0.6
    xy[grid] = np.round(xy[grid] * 24 * 4) / (24 * 4)          # quarter pixels of a 48-pixel wide viewport...
    ties = rng.random(count) < 0.2
    xy[ties] += 1 / (24 * 512)                                   # ...and 1/512 off them
    w = np.where(rng.random((count, 1)) < 0.3, rng.uniform(0.4, 2.0, (count, 1)), 1.0)
    z = rng.uniform(-0.95, 0.95, (count, 1))
    return np.concatenate([xy, z, np.ones((count, 1))], axis=1) * w


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(9)
    bands = [(moderngl.LINES, 1.0, moderngl.LAST_VERTEX_CONVENTION), (moderngl.LINE_STRIP, 1.0,
             moderngl.FIRST_VERTEX_CONVENTION), (moderngl.LINE_LOOP, 2.5, moderngl.LAST_VERTEX_CONVENTION),
             (moderngl.LINES, 6.0, moderngl.FIRST_VERTEX_CONVENTION), (moderngl.LINE_STRIP, 1.5,
             moderngl.LAST_VERTEX_CONVENTION), (moderngl.LINES, 1.0, moderngl.LAST_VERTEX_CONVENTION)]
    for band, (mode, width, convention) in enumerate(bands):
        ctx.viewport = (band % 2 * 48, band // 2 * 32, 48, 32)
        ctx.line_width = width
        ctx.provoking_vertex = convention
        prog["show_bits"].value = band == len(bands) - 1
        count = 24 if mode == moderngl.LINES else 12
        rows = np.concatenate([_ends(rng, count), rng.uniform(0.1, 1.0, (count, 3))], axis=1).astype("f4")
        ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "4f 3f", "in_pos", "in_color")]).render(mode)
    ctx.line_width = 1.0
    ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
    return fbo
