"""The benchmark suite runs (one small scene, one frame): its harness, table and JSON stay working.
It measures nothing here: speed is measured by running `python -m benchmarks`, never asserted."""
import json

import pytest

from benchmarks.__main__ import main

pytestmark = pytest.mark.gl


def test_benchmark_harness_runs_and_frames_agree(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert main(["--repeat", "1", "--no-startup", "--stages", "--only", "fill-bound", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    (row,) = result["rows"]
    assert row["identical"] and row["triangles"] == 6400 and set(row["stages_ms"]) >= {"vertex", "output"}
    assert "geometric mean" in capsys.readouterr().out
