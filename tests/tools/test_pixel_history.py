"""Pixel history (pipeline/history.py) and `python -m pipeline explain`: the fragments recorded at a pixel
against what the scene's geometry says by hand (which draws and primitives cover it, their depths, colours and
varyings), and the pictures drawn while recording against OpenGL's."""
import json
import subprocess
import sys

import numpy as np
import pytest

import pipeline
from pipeline.glsl import *
from tests.helpers import REPO, SCENES, on_both

SIZE = (8, 8)
# a full-screen quad (two triangles: 0 below the diagonal y = x, 1 above it) at NDC depth z, of one colour
QUAD = [(-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1)]


def quad(z, colour):
    return [(x, y, z, *colour) for x, y in QUAD]


def vertex(in_pos: vec3, in_col: vec3) -> {"gl_Position": vec4, "v_col": vec3}:
    return vec4(in_pos, 1.0), in_col


def fragment(v_col: vec3) -> vec4:
    if v_col.z == 1.0:            # the blue quad is discarded
        discard()
    return vec4(v_col, 1.0)


def draw_layers(ctx, layers, depth=True, mode=None, samples=0, program=None):
    """Each layer (a list of (x, y, z, r, g, b) vertices) drawn by its own render() call into a fresh
    framebuffer; returns the framebuffer."""
    fbo = ctx.framebuffer([ctx.renderbuffer(SIZE, samples=samples)],
                          ctx.depth_renderbuffer(SIZE, samples=samples) if depth else None)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    if depth:
        ctx.enable(pipeline.DEPTH_TEST)
    program = program or _program(ctx)
    for layer in layers:
        buffer = ctx.buffer(np.array(layer, np.float32).tobytes())
        ctx.vertex_array(program, [(buffer, "3f 3f", "in_pos", "in_col")]).render(
            pipeline.TRIANGLES if mode is None else mode)
    return fbo


def _program(ctx):
    if isinstance(ctx, pipeline.Context):
        return ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    return ctx.program(*pipeline.glsl_source(vertex, fragment))


LAYERS = [quad(0.0, (1.0, 0.0, 0.0)),      # draw 0: depth 0.5, passes
          quad(0.5, (0.0, 0.5, 0.0)),      # draw 1: depth 0.75, behind: fails
          quad(-0.5, (0.0, 0.0, 1.0)),     # draw 2: depth 0.25, passes, discarded
          quad(-0.5, (0.0, 1.0, 0.25))]    # draw 3: depth 0.25, passes (LESS: not equal to nothing before)


def test_each_fragment_of_a_pixel_is_recorded_in_draw_order_with_its_verdicts():
    ctx = pipeline.create_context(history=[(3, 5), (5, 3)])
    fbo = draw_layers(ctx, LAYERS)
    above, below = ctx.pixel_history(3, 5), ctx.pixel_history(5, 3)
    assert [f["draw"] for f in above] == [0, 1, 2, 3]
    assert [f["primitive"] for f in above] == [1] * 4 and [f["primitive"] for f in below] == [0] * 4
    assert [f["depth"] for f in above] == [0.5, 0.75, 0.25, 0.25]
    assert [f["depth_test"] for f in above] == ["passed", "failed", "passed", "passed"]
    assert [f["discarded"] for f in above] == [False, False, True, False]
    assert [f["color"] for f in above] == [[1.0, 0.0, 0.0, 1.0], [0.0, 0.5, 0.0, 1.0], None, [0.0, 1.0, 0.25, 1.0]]
    assert [f["inputs"] for f in above] == [{"v_col": [1.0, 0.0, 0.0]}, {"v_col": [0.0, 0.5, 0.0]},
                                            {"v_col": [0.0, 0.0, 1.0]}, {"v_col": [0.0, 1.0, 0.25]}]
    assert all(f["instance"] == 0 and f["framebuffer"] is fbo for f in above)
    # triangle 1 of the quad is (-1,-1), (1,1), (-1,1): window (0, 0), (8, 8), (0, 8), in the order set up
    assert sorted(tuple(v[:2]) for v in above[0]["vertices"]) == [(0.0, 0.0), (0.0, 8.0), (8.0, 8.0)]
    assert all(v[2] == 0.5 and v[3] == 1.0 for v in above[0]["vertices"])
    final = np.frombuffer(fbo.read(components=4), np.uint8).reshape(8, 8, 4)
    assert final[5, 3].tolist() == [0, 255, 64, 255]


@pytest.mark.gl
def test_drawing_while_recording_draws_what_opengl_draws():
    watched = [(x, y) for x in range(8) for y in range(0, 8, 3)]

    def drawn(ctx):
        return draw_layers(ctx, LAYERS).read(components=4)

    emulated, expected = on_both(drawn)
    ctx = pipeline.create_context(history=watched)
    assert drawn(ctx) == expected == emulated


def test_a_pixel_reached_by_more_fragments_than_first_fit_is_drawn_again_with_room_for_all():
    """40 full-screen triangles in one draw: more than the first arrays hold, so the batch is drawn again."""
    layers = [[(-1, -1, 0, k / 64, 0, 0), (3, -1, 0, k / 64, 0, 0), (-1, 3, 0, k / 64, 0, 0)] for k in range(40)]
    ctx = pipeline.create_context(history=[(2, 2)])
    fbo = draw_layers(ctx, [sum(layers, [])], depth=False)
    fragments = ctx.pixel_history(2, 2)
    assert [f["primitive"] for f in fragments] == list(range(40))
    assert [f["depth_test"] for f in fragments] == ["off"] * 40
    assert [f["color"][0] for f in fragments] == [np.float32(k / 64) for k in range(40)]
    final = np.frombuffer(fbo.read(components=4), np.uint8).reshape(8, 8, 4)
    assert final[2, 2].tolist() == [round(39 / 64 * 255), 0, 0, 255]


def instanced_vertex(in_pos: vec3, in_col: vec3, gl_InstanceID: int) -> {"gl_Position": vec4, "v_col": vec3}:
    # instance i covers the columns 2i and 2i + 1
    return vec4(in_pos.x * 0.25 - 0.75 + float(gl_InstanceID) * 0.5, in_pos.y, in_pos.z, 1.0), in_col


def test_primitives_are_counted_in_their_draw_and_instance():
    ctx = pipeline.create_context(history=[(5, 6), (4, 1)])
    fbo = ctx.simple_framebuffer(SIZE)
    fbo.use()
    program = ctx.program(vertex_shader=instanced_vertex, fragment_shader=fragment)
    strip = np.array([(-1, -1, 0, 1, 0, 0), (1, -1, 0, 1, 0, 0), (-1, 1, 0, 1, 0, 0), (1, 1, 0, 1, 0, 0)], np.float32)
    ctx.vertex_array(program, [(ctx.buffer(strip.tobytes()), "3f 3f", "in_pos", "in_col")]).render(
        pipeline.TRIANGLE_STRIP, instances=4)
    # column 5 is instance 2's; the strip's triangle 0 is (-1,-1), (1,-1), (-1,1): below x + y = 0 of the instance
    (top,), (bottom,) = ctx.pixel_history(5, 6), ctx.pixel_history(4, 1)
    assert (top["instance"], top["primitive"]) == (2, 1)
    assert (bottom["instance"], bottom["primitive"]) == (2, 0)


def test_a_clipped_triangle_keeps_its_index_and_wireframe_lines_their_triangle():
    far_away = [(5, 5, 0, 1, 0, 0), (6, 5, 0, 1, 0, 0), (5, 6, 0, 1, 0, 0)]   # outside the view: clipped away
    crossing = [(-1, -1, 0, 1, 0, 0), (9, -1, 0, 1, 0, 0), (-1, 9, 0, 1, 0, 0)]  # clipped to the view
    ctx = pipeline.create_context(history=[(1, 1), (0, 3)])
    draw_layers(ctx, [far_away * 3 + crossing], depth=False)
    assert [f["primitive"] for f in ctx.pixel_history(1, 1)] == [3]
    ctx.wireframe = True
    inner_quad = [(x * 0.875, y * 0.875, 0, 1, 0, 0) for x, y in QUAD]     # window x and y from 0.5 to 7.5
    fbo = draw_layers(ctx, [far_away + inner_quad], depth=False)
    # the left edge x = 0.5 of the quad's triangle 1 (above the diagonal) is drawn in column 0
    assert [(f["draw"], f["primitive"]) for f in ctx.pixel_history(0, 3, framebuffer=fbo)] == [(1, 2)]


def test_points_and_lines_are_primitives_too():
    ctx = pipeline.create_context(history=[(6, 2), (0, 4), (3, 0)])
    points = [(-1 + (2 * k + 1) / 8, -1 + 5 / 8, 0, 1, 0, 0) for k in range(8)]   # pixel centres of row 2
    draw_layers(ctx, [points], depth=False, mode=pipeline.POINTS)
    assert [f["primitive"] for f in ctx.pixel_history(6, 2)] == [6]
    square = [(-0.9375, -0.9375, 0, 1, 0, 0), (0.9375, -0.9375, 0, 1, 0, 0), (0.9375, 0.9375, 0, 1, 0, 0),
              (-0.9375, 0.9375, 0, 1, 0, 0)]
    fbo = draw_layers(ctx, [square], depth=False, mode=pipeline.LINE_LOOP)
    # window x and y from 0.25 to 7.75: the bottom edge is line 0, the closing left edge line 3
    assert [f["primitive"] for f in ctx.pixel_history(3, 0, fbo)] == [0]
    assert [f["primitive"] for f in ctx.pixel_history(0, 4, fbo)] == [3]


def test_multisampled_fragments_say_which_samples_they_cover():
    # the left edge of pixel 4's samples: x offsets 0.375, 0.875, 0.125, 0.625 (llvmpipe's 4x pattern); an
    # edge at x = 4.5 covers samples 0 and 2
    left = [(x if x < 0 else 0.125, y, 0, 1, 0, 0) for x, y in QUAD]
    ctx = pipeline.create_context(history=[(4, 3), (3, 3)])
    draw_layers(ctx, [left], samples=4)
    (edge,), (inside,) = ctx.pixel_history(4, 3), ctx.pixel_history(3, 3)
    assert edge["samples"] == {"covered": [0, 2], "passed": [0, 2]}
    assert inside["samples"] == {"covered": [0, 1, 2, 3], "passed": [0, 1, 2, 3]}


def slope_vertex(in_pos: vec3, in_col: vec3) -> {"gl_Position": vec4, "v_u": float}:
    return vec4(in_pos, 1.0), in_pos.x


def slope_fragment(v_u: float) -> vec4:
    return vec4(dFdx(v_u), dFdy(v_u), 0.0, 1.0)


def test_shaders_run_in_quads_are_recorded_per_lane():
    """v_u is NDC x: across 8 pixels it grows 0.25 a pixel, which dFdx gives exactly."""
    ctx = pipeline.create_context(history=[(2, 7), (3, 0)])
    program = ctx.program(vertex_shader=slope_vertex, fragment_shader=slope_fragment)
    draw_layers(ctx, [quad(0.0, (1, 0, 0))], program=program)
    for pixel in ((2, 7), (3, 0)):
        (f,) = ctx.pixel_history(*pixel)
        assert f["color"] == [0.25, 0.0, 0.0, 1.0]
        assert f["inputs"]["v_u"] == [np.float32(-1 + (pixel[0] + 0.5) / 4)]


def test_shaders_run_in_quads_into_a_multisampled_framebuffer_say_which_samples_they_cover():
    ctx = pipeline.create_context(history=[(4, 3), (2, 2)])
    program = ctx.program(vertex_shader=slope_vertex, fragment_shader=slope_fragment)
    left = [(x if x < 0 else 0.125, y, 0, 1, 0, 0) for x, y in QUAD]     # the edge at x = 4.5, as above
    draw_layers(ctx, [left], samples=4, program=program)
    (edge,), (inside,) = ctx.pixel_history(4, 3), ctx.pixel_history(2, 2)
    assert edge["samples"]["covered"] == [0, 2] and inside["samples"]["covered"] == [0, 1, 2, 3]
    assert inside["color"][:2] == [0.25, 0.0]


@pytest.mark.gl
@pytest.mark.parametrize("name", ["antialiasing", "wireframe", "points"])
def test_scenes_drawn_while_recording_are_drawn_as_opengl_draws_them(name, monkeypatch):
    """Multisampling, quads and sampler2DMS; wireframe lines; points: with a grid of pixels watched."""
    from pipeline.tools import scene
    module = scene.load_scene(SCENES / f"{name}.py")
    watched = [(x, y) for x in range(0, 512, 7) for y in range(0, 512, 11)]
    monkeypatch.setattr(scene, "_emulator_context", lambda: pipeline.create_context(history=watched))
    emulated, expected = scene.render_both(module)
    assert np.array_equal(emulated, expected)


def test_history_in_debug_mode_records_the_same():
    records = []
    for debug in (False, True):
        ctx = pipeline.create_context(debug=debug, history=[(3, 5)])
        fbo = draw_layers(ctx, LAYERS)
        records.append([{k: v for k, v in f.items() if k != "framebuffer"} for f in ctx.pixel_history(3, 5)])
    assert records[0] == records[1]


def test_history_mistakes_are_named():
    with pytest.raises(pipeline.Error, match="pixel_history: this context records no pixel history"):
        pipeline.create_context().pixel_history(0, 0)
    with pytest.raises(pipeline.Error, match=r"pixel \(1, 2\) is not watched"):
        pipeline.create_context(history=[(0, 0)]).pixel_history(1, 2)
    with pytest.raises(pipeline.Error, match="history must be a list of"):
        pipeline.create_context(history=[3])
    with pytest.raises(pipeline.Error, match="cannot be combined"):
        pipeline.create_context(stage_timing=True, history=[(0, 0)])


def _explain(*arguments):
    return subprocess.run([sys.executable, "-m", "pipeline", "explain", *map(str, arguments)], cwd=REPO,
                          capture_output=True, text=True)


def test_explain_prints_exactly_one_json_object_of_the_contract():
    result = _explain(SCENES / "demo.py", 128, 96, "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert list(report) == ["pixel", "final", "fragments"] and report["pixel"] == [128, 96]
    assert len(report["final"]) == 4 and report["fragments"]
    for f in report["fragments"]:
        assert {"draw", "primitive", "depth", "depth_test", "discarded", "color", "inputs"} <= set(f)
        assert f["depth_test"] in ("passed", "failed", "off") and len(f["color"]) == 4
        assert set(f["inputs"]) == {"v_color"}
    drawn = [f for f in report["fragments"] if f["depth_test"] == "passed" and not f["discarded"]]
    assert report["final"] == [round(c * 255) for c in drawn[-1]["color"]]   # the last one kept wins


def test_explain_prints_a_table_and_refuses_a_pixel_outside_the_image():
    result = _explain(SCENES / "demo.py", 128, 96)
    assert result.returncode == 0, result.stderr
    assert "depth test" in result.stdout and "barycentrics at the pixel centre" in result.stdout
    assert "final bytes" in result.stdout
    outside = _explain(SCENES / "demo.py", 400, 0)
    assert outside.returncode == 2 and "outside the scene's 256x192 image" in outside.stderr


def test_barycentrics_of_the_pixel_centre_are_worked_out_in_screen_space_and_with_perspective():
    from pipeline.tools.explain import barycentrics
    flat = [[0, 0, 0.5, 1.0], [4, 0, 0.5, 1.0], [0, 4, 0.5, 1.0]]
    assert barycentrics(flat, 0, 0) == ((0.75, 0.125, 0.125), (0.75, 0.125, 0.125))   # centre (0.5, 0.5)
    deep = [[0, 0, 0.5, 1.0], [4, 0, 0.5, 2.0], [0, 4, 0.5, 1.0]]                        # 1/w weights 1, 2, 1
    screen, perspective = barycentrics(deep, 0, 0)
    assert screen == (0.75, 0.125, 0.125)
    assert perspective == pytest.approx((0.75 / 1.125, 0.25 / 1.125, 0.125 / 1.125))
    assert barycentrics([[1, 1, 0, 1]] * 3, 1, 1) is None                                  # a point
