"""Points as llvmpipe draws them (notes/llvmpipe-points.md): squares of max(1, round(size)) pixels, their corner
rounded half away from zero, sizes from ctx.point_size, or with PROGRAM_POINT_SIZE from the vertex shader's
gl_PointSize (255 at most); gl_PointCoord across each square (t from the top), perspective-divided varyings
and the depth test. The bands: ctx.point_size without PROGRAM_POINT_SIZE (the shader's gl_PointSize ignored),
then per-vertex sizes on a 1/512 grid with perspective w, in a viewport smaller than the framebuffer that the
points spill past only without PROGRAM_POINT_SIZE; the top band shows the bits of gl_PointCoord. One Python
source: OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 96)


def vertex(in_pos: vec4, in_size: float, in_color: vec3) -> {"gl_PointSize": float, "v_color": vec3,
                                                              "v_flat": flat(vec3)}:
    return in_pos, in_size, in_color, in_color


def fragment(v_color: vec3, v_flat: vec3, gl_PointCoord: vec2, gl_FragCoord: vec4, *, show_bits: bool) -> vec4:
    if show_bits:  # s in even columns, t in odd ones
        bits = floatBitsToUint(gl_PointCoord.x if int(gl_FragCoord.x) % 2 == 0 else gl_PointCoord.y)
        return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                    float(bits & 255)) / 255.0
    return vec4(gl_PointCoord, v_color.b * v_flat.r, gl_FragCoord.z)


def _points(rng, count, spread=1.1):
    w = rng.uniform(0.5, 2.0, (count, 1))
    xy = np.round(rng.uniform(-spread, spread, (count, 2)) * 512) / 512
    position = np.concatenate([xy, rng.uniform(-0.9, 0.9, (count, 1)), np.ones((count, 1))], axis=1) * w
    size = np.round(rng.uniform(0.1, 30.0, (count, 1)) * 512) / 512
    size[::7] = rng.choice([0.5, 1.0, 1.5, 2.0, 2.5, 254.9, 300.0], (len(size[::7]), 1)) if count > 7 else size[::7]
    return np.concatenate([position, size, rng.uniform(0.1, 1.0, (count, 3))], axis=1).astype("f4")


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(5)
    bands = [(False, 3.0, (0, 0, 96, 24)), (False, 8.6, (8, 24, 40, 24)), (True, 1.0, (52, 24, 40, 24)),
             (True, 1.0, (0, 48, 96, 32)), (True, 1.0, (0, 80, 96, 16))]
    for band, (program_point_size, point_size, viewport) in enumerate(bands):
        (ctx.enable if program_point_size else ctx.disable)(moderngl.PROGRAM_POINT_SIZE)
        ctx.point_size = point_size
        ctx.viewport = viewport
        prog["show_bits"].value = band == len(bands) - 1
        rows = _points(rng, 40 if band < 3 else 60)
        if band == len(bands) - 1:
            rows[:, 4] = np.minimum(rows[:, 4], 9.0)
        vbo = ctx.buffer(rows.tobytes())
        ctx.vertex_array(prog, [(vbo, "4f f 3f", "in_pos", "in_size", "in_color")]).render(moderngl.POINTS)
        fbo.read()                        # a read-back: the next draw computes llvmpipe's draw regions afresh
    ctx.disable(moderngl.PROGRAM_POINT_SIZE)
    ctx.point_size = 1.0
    return fbo
