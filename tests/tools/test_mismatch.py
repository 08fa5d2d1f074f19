"""`compare --explain` (pipeline/tools/mismatch.py) on scenes whose two sides differ on purpose, each in one
known way (tests/tools/mismatch_scenes/): the class it gives every differing pixel, and for colour
differences the stage it finds, against what each scene was made to do."""
import json

import pytest

from pipeline.__main__ import main
from pipeline.tools import mismatch
from tests.helpers import REPO

SCENES = REPO / "tests" / "tools" / "mismatch_scenes"


def explained(name, tmp_path):
    return mismatch.explain_scene(SCENES / f"{name}.py", tmp_path)


@pytest.mark.gl
def test_arithmetic_in_the_fragment_shader_is_found_with_identical_inputs(tmp_path):
    report = explained("arithmetic", tmp_path)
    assert report["differing_pixels"] == 256 and report["classes"] == {"colour": 256}
    assert report["stages"] == {"inputs identical": 256}
    assert {p["difference"] for p in report["pixels"]} == {64}   # red 128 against 64


@pytest.mark.gl
def test_an_input_one_ulp_apart_is_named(tmp_path):
    report = explained("inputs", tmp_path)
    assert report["classes"] == {"colour": 256} and report["stages"] == {"inputs differ": 256}
    assert {p["stage"] for p in report["pixels"]} == {
        "inputs differ: v_shade by 1 ulp (emulator 0x3f000001, OpenGL 0x3f000000)"}


@pytest.mark.gl
def test_coverage_differences_name_the_side_and_the_nearest_edge(tmp_path):
    report = explained("coverage", tmp_path)
    assert report["classes"] == {"coverage": 16}
    assert {(p["x"], p["covered_by"]) for p in report["pixels"]} == {(8, "opengl")}
    for p in report["pixels"]:   # the emulator's quad ends at x = 8: half a pixel from column 8's centres
        assert p["edge_distance"] == 0.5 and p["edge"] in ("(8, 0)-(8, 16)", "(8, 16)-(8, 0)")
        assert p["triangle"]["draw"] == 0


@pytest.mark.gl
def test_depth_differences_say_which_fragment_won_on_each_side(tmp_path):
    report = explained("depth", tmp_path)
    assert report["classes"] == {"depth": 256}
    for p in report["pixels"]:
        assert (p["emulator_kept"]["draw"], p["emulator_kept"]["depth"]) == (0, 0.25)
        assert (p["opengl_kept"]["draw"], p["opengl_kept"]["depth"]) == (1, 0.75)


@pytest.mark.gl
def test_compare_explain_prints_the_summary_and_writes_the_report(tmp_path, capsys):
    assert main(["compare", str(SCENES / "inputs.py"), "--explain", "--out", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "explained 256 of 256 differing pixels" in out and "inputs differ: v_shade by 1 ulp" in out
    report = json.loads((tmp_path / "inputs_explain.json").read_text())
    assert report["classes"] == {"colour": 256}


def test_the_input_bits_shader_runs_the_original_then_writes_the_bits():
    source = "#version 330\nflat in ivec2 v_id;\nin vec3 v_n;\nlayout(location = 0) out vec4 colour;\n" \
             "void main() { colour = vec4(v_n, 1.0); }\n"
    shader = mismatch.input_bits_shader(source, "v_n", 2)
    assert "void original_main()" in shader and "original_main();" in shader
    assert "uint bits = floatBitsToUint(v_n[2]);" in shader and "colour = vec4(float(bits & 255u)" in shader
    assert "uint bits = uint(v_id[1]);" in mismatch.input_bits_shader(source, "v_id", 1)
    assert mismatch.input_bits_shader(source, "v_missing", 0) is None
