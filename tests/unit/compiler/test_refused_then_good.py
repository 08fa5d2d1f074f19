"""Issue 13: shaders refused one after another in one process, then good ones drawn, must neither crash the
interpreter nor change what the good ones draw, with a cold kernel cache and then the warm one it left.
Each run is a subprocess, so a crash is a failure of this test, not the end of the suite."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.shaders_for_tests import broken

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parents[3]
BAD = [name for name in dir(broken) if name.startswith("fragment_")]
GOOD_SCENES = ["lit_spheres", "discard_fragcoord", "varyings"]

SCRIPT = """
import json, sys
import numpy as np
import pipeline
from pipeline.tools.scene import render_both
from tests.shaders_for_tests import broken

refused = {}
ctx = pipeline.create_context()
for name in sys.argv[1].split(","):
    try:
        ctx.program(vertex_shader=broken.vertex, fragment_shader=getattr(broken, name))
        refused[name] = None
    except pipeline.ShaderCompileError as error:
        refused[name] = str(error)
identical = {}
for scene in sys.argv[2].split(","):
    emulator, reference = render_both(f"tests/scenes/{scene}.py")
    identical[scene] = bool(np.array_equal(emulator, reference))
print(json.dumps({"refused": refused, "identical": identical}))
"""


def test_refused_shaders_then_good_ones_in_one_process(tmp_path):
    environment = dict(os.environ, PIPELINE_CACHE_DIR=str(tmp_path), NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    for cache in ("cold", "warm"):
        run = subprocess.run([sys.executable, "-c", SCRIPT, ",".join(BAD), ",".join(GOOD_SCENES)], cwd=ROOT,
                             env=environment, capture_output=True, text=True, timeout=900)
        assert run.returncode == 0, f"{cache} cache: exit status {run.returncode}\n{run.stderr[-3000:]}"
        result = json.loads(run.stdout.strip().splitlines()[-1])
        for name, message in result["refused"].items():
            assert message is not None, f"{cache} cache: {name} was accepted"
            assert broken.__file__ in message and message.count("\n") <= 1, f"{cache} cache: {name}: {message}"
        assert result["identical"] == {scene: True for scene in GOOD_SCENES}, cache
