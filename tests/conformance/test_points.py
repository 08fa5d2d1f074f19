"""Points against llvmpipe where a scene cannot show it: which draws llvmpipe bounds by the viewport (with
PROGRAM_POINT_SIZE, as its draw regions were when last computed: at the first draw after a read-back, or after a
change of framebuffer, viewport or scissor; notes/llvmpipe-points.md section 2), and what the API refuses."""
import moderngl
import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from pipeline.tools.scene import program_pair
from tests.helpers import on_both


def vertex(in_pos: vec2) -> {"gl_PointSize": float}:
    return vec4(in_pos, 0.0, 1.0), 9.0


def fragment(gl_PointCoord: vec2) -> vec4:
    return vec4(gl_PointCoord, 1.0, 1.0)


# between two draws of a point spilling over the viewport's edge: what happens
SEQUENCES = {"off then on": ("off", "on"), "on then off": ("on", "off"), "off, clear, on": ("off", "clear", "on"),
             "off, scissored clear, on": ("off", "scissored clear", "on"),
             "off, read, on": ("off", "read", "on"), "on, finish, off": ("on", "finish", "off"),
             "off, viewport, on": ("off", "viewport", "on")}


def _sequence(steps):
    def run(ctx):
        fbo = ctx.simple_framebuffer((24, 16))
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 1.0)
        prog = program_pair(ctx, python=(vertex, fragment))
        ctx.point_size = 9.0
        ctx.viewport = (4, 4, 12, 8)
        out = []
        points = [np.array([0.9, 0.8], "f4"), np.array([-0.85, -0.9], "f4")]
        for step in steps:
            if step in ("on", "off"):
                (ctx.enable if step == "on" else ctx.disable)(moderngl.PROGRAM_POINT_SIZE)
                vbo = ctx.buffer(points.pop().tobytes())
                ctx.vertex_array(prog, [(vbo, "2f", "in_pos")]).render(moderngl.POINTS)
            elif step == "clear":
                fbo.clear(0.0, 0.0, 0.0, 1.0)
            elif step == "scissored clear":
                fbo.clear(0.0, 0.0, 0.0, 1.0, viewport=(0, 0, 1, 1))
            elif step == "read":
                out.append(fbo.read())
            elif step == "finish":
                ctx.finish()
            else:
                ctx.viewport = (4, 4, 12, 9)
                ctx.viewport = (4, 4, 12, 8)
                ctx.vertex_array(prog, [(ctx.buffer(np.array([5.0, 5.0], "f4").tobytes()), "2f", "in_pos")]).render(
                    moderngl.POINTS)                       # a draw outside the clip volume: nothing drawn
                ctx.viewport = (4, 4, 13, 8)
        ctx.disable(moderngl.PROGRAM_POINT_SIZE)
        ctx.point_size = 1.0
        return out + [fbo.read(components=4)]
    return run


@pytest.mark.gl
@pytest.mark.parametrize("name", SEQUENCES)
def test_the_viewport_bounds_points_as_llvmpipes_draw_regions_do(name):
    emulated, expected = on_both(_sequence(SEQUENCES[name]))
    assert emulated == expected


def test_point_and_line_settings_are_checked():
    ctx = pipeline.create_context()
    with pytest.raises(pipeline.Error, match="point_size must be greater than 0"):
        ctx.point_size = 0.0
    with pytest.raises(pipeline.Error, match="line_width must be greater than 0"):
        ctx.line_width = -1.0
    ctx.line_width = 300.0
    assert ctx.line_width == 300.0           # read back as given; drawn 255 pixels wide
    ctx.point_size = float("nan")        # GL accepts NaN (and +inf): a point of one pixel
    ctx.simple_framebuffer((4, 4)).use()
    prog = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    vao = ctx.vertex_array(prog, [(ctx.buffer(np.zeros(6, "f4").tobytes()), "2f", "in_pos")])
    with pytest.raises(pipeline.Error, match="reads gl_PointCoord, which GL defines for points only"):
        vao.render(moderngl.TRIANGLES)
    ctx.enable(moderngl.PROGRAM_POINT_SIZE)
    ctx.point_size = 20000.0
    with pytest.raises(pipeline.Error, match="wide-point triangles"):
        vao.render(moderngl.POINTS)
    with pytest.raises(pipeline.Error, match="TRIANGLES_ADJACENCY needs a geometry shader"):
        vao.render(moderngl.TRIANGLES_ADJACENCY)
