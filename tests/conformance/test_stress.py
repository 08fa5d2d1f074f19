"""Sizes and faults that break toys: a 10-million-triangle draw in bounded memory, a 4096x4096 framebuffer
identical to llvmpipe's, and draws that fail part way (an exception in a debug-mode shader, Ctrl-C)
leaving the framebuffer as it was and the context usable."""
import json
import subprocess
import sys

import numpy as np
import pytest

import pipeline
import shaders.color as color
from pipeline import draw
from pipeline.glsl import vec3, vec4
from pipeline.tools.scene import library_program
from tests.helpers import REPO, on_both

MEMORY_PROBE = """
import json, sys, threading, time, numpy as np, pipeline
import shaders.color as color

def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096

n = int(sys.argv[1])                        # a grid of about n triangles, drawn as one indexed draw
side = int((n / 2) ** 0.5) + 1
ctx = pipeline.create_context()
prog = ctx.program(vertex_shader=color.vertex, fragment_shader=color.fragment)
prog["mvp"].write(np.identity(4, dtype="f4"))
u, v = np.meshgrid(np.linspace(-1.2, 1.2, side + 1, dtype="f4"), np.linspace(-1.2, 1.2, side + 1, dtype="f4"))
vertices = np.stack([u, v, u * 0.3, (u + 1) / 2, (v + 1) / 2, u * 0 + 0.5], -1).reshape(-1, 6)
a = (np.arange(side)[:, None] * (side + 1) + np.arange(side)[None, :]).reshape(-1).astype("u4")
indices = np.stack([a, a + 1, a + side + 1, a + 1, a + side + 2, a + side + 1], 1).reshape(-1)
vbo, ibo = ctx.buffer(vertices), ctx.buffer(indices)
input_bytes = vbo.size + ibo.size
del vertices, indices, u, v, a
vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")], index_buffer=ibo)
fbo = ctx.simple_framebuffer((256, 256))
fbo.use()
vao.render(vertices=6)                      # compile and warm up outside the measurement
baseline = peak = rss()
done = False
def sample():
    global peak
    while not done:
        peak = max(peak, rss())
        time.sleep(0.002)
thread = threading.Thread(target=sample)
thread.start()
start = time.perf_counter()
vao.render()
seconds = time.perf_counter() - start
done = True
thread.join()
print(json.dumps({"triangles": vao.vertices // 3, "input": input_bytes, "vertex_buffer": vbo.size,
                  "extra": peak - baseline, "seconds": seconds}))
"""


def measure(triangles):
    out = subprocess.run([sys.executable, "-c", MEMORY_PROBE, str(triangles)], cwd=REPO, capture_output=True,
                         text=True, timeout=600, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_ten_million_triangles_in_bounded_memory():
    small, large = measure(3_000_000), measure(10_000_000)  # both above draw.KEPT_PLAN_TRIANGLES
    assert large["triangles"] >= 10_000_000
    # What a draw allocates beyond its inputs does not grow with the triangle count: batches are bounded,
    # only the decoded vertex attributes (float32, as large as the vertex buffer) scale with the mesh.
    # Anything kept per triangle would add at least 12 bytes a triangle (another 100 MiB) on top.
    growth = large["extra"] - small["extra"]
    assert growth < (large["vertex_buffer"] - small["vertex_buffer"]) + 32 * 2**20, (small, large)
    print(f"\n10M triangles: {large['seconds']:.1f} s, inputs {large['input'] / 2**20:.0f} MiB, "
          f"peak extra {large['extra'] / 2**20:.0f} MiB (3M: {small['extra'] / 2**20:.0f} MiB)")


def draw_big(ctx, size=(4096, 4096)):
    prog = library_program(ctx, "color")
    prog["mvp"].write(np.identity(4, dtype="f4").tobytes())
    rng = np.random.default_rng(9)
    data = np.concatenate([rng.uniform(-1.3, 1.3, (30, 2)), rng.uniform(-1, 1, (30, 1)), rng.random((30, 3))], 1)
    vao = ctx.vertex_array(prog, [(ctx.buffer(data.astype("f4").tobytes()), "3f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer(size)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
    ctx.enable(pipeline.DEPTH_TEST)
    vao.render()
    return fbo.read(components=4), fbo.read(attachment=-1, components=1, dtype="f4")


@pytest.mark.gl
def test_4096_framebuffer_matches_llvmpipe():
    emulated, expected = on_both(draw_big)
    assert emulated[0] == expected[0] and emulated[1] == expected[1]


def raising_fragment(v_color: vec3, gl_FragCoord: vec4) -> vec4:
    if gl_FragCoord.x > 5.0:
        raise ValueError("a bug in the user's shader")
    return vec4(v_color, 1.0)


def triangles(ctx, fragment=color.fragment, copies=4):
    prog = ctx.program(vertex_shader=color.vertex, fragment_shader=fragment)
    prog["mvp"].write(np.identity(4, dtype="f4"))
    data = np.array([[-1, -1, 0, 1, 0, 0], [3, -1, 0, 0, 1, 0], [-1, 3, 0, 0, 0, 1]] * copies, "f4")
    return ctx.vertex_array(prog, [(ctx.buffer(data), "3f 3f", "in_pos", "in_color")])


def setup_scene(ctx, fragment=color.fragment, size=(16, 16)):
    fbo = ctx.simple_framebuffer(size)
    fbo.use()
    fbo.clear(0.2, 0.4, 0.6, 1.0, depth=0.75)
    return triangles(ctx, fragment), fbo


def snapshot(fbo):
    return fbo.read(components=4), fbo.read(attachment=-1, components=1, dtype="f4")


def test_exception_in_debug_shader_leaves_framebuffer_and_context_usable():
    ctx = pipeline.create_context(debug=True)
    vao, fbo = setup_scene(ctx, raising_fragment)
    ctx.enable(pipeline.DEPTH_TEST)
    before = snapshot(fbo)
    with pytest.raises(ValueError, match="user's shader"):
        vao.render()
    assert snapshot(fbo) == before
    triangles(ctx).render()  # the context still draws
    assert snapshot(fbo) != before


def test_interrupt_during_long_draw_restores_framebuffer(monkeypatch):
    ctx = pipeline.create_context()
    fbo = setup_scene(ctx)[1]
    vao = triangles(ctx, copies=4 * 1365)  # four of Mesa's 1365-triangle segments
    ctx.enable(pipeline.DEPTH_TEST)
    before = snapshot(fbo)
    monkeypatch.setattr(draw, "BATCH_TRIANGLES", 1)  # a segment a batch: a "long" draw of 4 batches
    calls = []
    real = draw._geometry

    def interrupted(*args):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(draw, "_geometry", interrupted)
    with pytest.raises(KeyboardInterrupt):
        vao.render()
    assert len(calls) == 3 and snapshot(fbo) == before
    monkeypatch.setattr(draw, "_geometry", real)
    vao.render()
    assert snapshot(fbo) != before
