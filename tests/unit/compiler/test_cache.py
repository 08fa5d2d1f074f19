"""A second process loads every compiled loop from the on-disk cache: it compiles nothing."""
import json
import os
import subprocess
import sys

from tests.helpers import REPO

PROBE = """
import json, numpy as np, pipeline
from pipeline.geometry import clipping
import shaders.color as color
ctx = pipeline.create_context()
prog = ctx.program(vertex_shader=color.vertex, fragment_shader=color.fragment)
vbo = ctx.buffer(np.array([[-2, -1, 0, 1, 0, 0], [1, -1, 0, 0, 1, 0], [0, 1, 0, 0, 0, 1]], "f4"))
vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_color")])
fbo = ctx.simple_framebuffer((8, 8))
fbo.use()
prog["mvp"].write(np.identity(4, dtype="f4"))
vao.render()
kernels = prog._kernels["output"]
loops = {"vertex": kernels.run_vertex_shader, "fragment": kernels.run_fragment_stage,
         "clip": clipping.clip_triangles, "pipeline flags": clipping.through_pipeline}
print(json.dumps({name: [len(d.stats.cache_hits), len(d.stats.cache_misses)] for name, d in loops.items()}))
"""


def run_probe(cache):
    env = dict(os.environ, PIPELINE_CACHE_DIR=str(cache), NUMBA_CACHE_DIR=str(cache / "numba"))
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=REPO, env=env, capture_output=True, text=True,
                         timeout=300, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_second_process_compiles_nothing(tmp_path):
    first = run_probe(tmp_path)
    assert all(misses == 1 for hits, misses in first.values()), first   # cold: compiled and saved
    second = run_probe(tmp_path)
    assert all(hits == 1 and misses == 0 for hits, misses in second.values()), second
