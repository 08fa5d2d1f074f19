"""The shader fuzzer's seeded subset: random programs, valid and broken, compiled, refused and drawn in one
process, then again in a fresh one that loads every kernel from the cache (issue 13). Valid programs are
identical to llvmpipe; broken ones are refused with their file and line; no process dies."""
import numpy as np
import pytest

from pipeline.__main__ import main
from pipeline.tools import shader_fuzz


def test_cases_are_reproducible_and_some_are_broken():
    cases = [shader_fuzz.random_case(np.random.default_rng([5, i]), f"s{i}") for i in range(60)]
    assert cases[7].python == shader_fuzz.random_case(np.random.default_rng([5, 7]), "s7").python
    kinds = {case.broken for case in cases}
    assert kinds == {None, *shader_fuzz.BROKEN}
    for case in cases:
        if case.broken:
            assert case.line is not None and 1 <= case.line <= len(case.python.splitlines())


@pytest.mark.gl
def test_seeded_programs_cold_then_warm(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PIPELINE_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache" / "numba"))
    status = main(["fuzz-shaders", "--programs", "8", "--seed", "1", "--out", str(tmp_path / "programs"),
                   "--no-progress"])
    output = capsys.readouterr().out
    assert status == 0, output
    for number in (1, 2):
        assert f"pass {number}: " in output and "0 different" in output and "0 wrongly handled" in output
