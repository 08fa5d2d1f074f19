"""compare_images / diff_image on hand-made arrays, and the `compare` CLI end
to end with the emulator side pointed at a second moderngl context."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from pipeline.tools import compare, scene
from pipeline.__main__ import main
from tests.helpers import REPO, SCENES

SMOKE = SCENES / "_cli_smoke.py"


def blank(w=4, h=3, value=(0, 0, 0, 0)):
    img = np.zeros((h, w, 4), dtype=np.uint8)
    img[:] = value
    return img


# --- compare_images -------------------------------------------------------

def test_identical_images():
    a = blank()
    a[1, 2] = (10, 20, 30, 255)
    r = compare.compare_images(a, a.copy())
    assert r["identical"] is True
    assert r["pixels"] == 12 and r["width"] == 4 and r["height"] == 3
    assert r["equal_pixels"] == 12 and r["equal_fraction"] == 1.0
    assert r["within_1_fraction"] == 1.0
    assert r["coverage_mismatches"] == 0
    assert r["max_diff"] == 0 and r["max_diff_at"] is None


def test_differences_counted_and_located():
    ref = blank(value=(100, 100, 100, 255))
    emu = ref.copy()
    emu[0, 0, 1] = 101  # 1 LSB, green, at (x=0, y=0)
    emu[2, 3, 0] = 93  # 7 LSB, red, at (x=3, y=2) -- row 2 is the top row
    emu[1, 1] = (99, 101, 100, 254)  # 1 LSB in three channels
    r = compare.compare_images(emu, ref)
    assert r["identical"] is False
    assert r["equal_pixels"] == 9
    assert r["equal_fraction"] == pytest.approx(9 / 12)
    assert r["within_1_pixels"] == 11
    assert r["within_1_fraction"] == pytest.approx(11 / 12)
    assert r["max_diff"] == 7
    assert r["max_diff_at"] == {"x": 3, "y": 2, "emulator": [93, 100, 100, 255],
                                "reference": [100, 100, 100, 255]}
    assert r["coverage_mismatches"] == 0  # nothing is background here
    json.dumps(r)  # JSON-able


def test_largest_difference_handles_underflow():
    ref = blank()
    emu = blank()
    ref[0, 1] = (255, 0, 0, 255)
    emu[0, 1] = (0, 0, 0, 255)
    r = compare.compare_images(emu, ref)
    assert r["max_diff"] == 255
    assert r["max_diff_at"]["x"] == 1 and r["max_diff_at"]["y"] == 0


def test_coverage_mismatch_default_background():
    ref = blank()
    emu = blank()
    emu[0, 0] = (0, 0, 0, 1)  # covered only on the emulator (alpha differs)
    ref[2, 1] = (5, 0, 0, 255)  # covered only on the reference
    ref[1, 1] = emu[1, 1] = (9, 9, 9, 9)  # covered in both, equal
    r = compare.compare_images(emu, ref)
    assert r["coverage_mismatches"] == 2
    assert r["emulator_only"] == 1 and r["reference_only"] == 1


def test_coverage_with_custom_background():
    bg = (10, 20, 30, 255)
    ref = blank(value=bg)
    emu = blank(value=bg)
    emu[0, 0] = (0, 0, 0, 0)  # differs from bg -> covered
    r = compare.compare_images(emu, ref, background=bg)
    assert r["coverage_mismatches"] == 1 and r["emulator_only"] == 1
    r0 = compare.compare_images(ref, ref.copy(), background=(0, 0, 0, 0))
    assert r0["coverage_mismatches"] == 0  # both fully "covered"


def test_shape_mismatch_is_an_error():
    with pytest.raises(ValueError, match="sizes differ"):
        compare.compare_images(blank(4, 3), blank(3, 4))
    with pytest.raises(ValueError):
        compare.compare_images(blank().astype(np.float32), blank())


def test_diff_image_colours():
    ref = blank(value=(50, 50, 50, 255))
    emu = ref.copy()
    emu[0, 0, 0] = 51  # 1 LSB
    emu[0, 1, 0] = 50 + 200  # large
    emu[0, 2] = (0, 0, 0, 0)  # coverage differs
    d = compare.diff_image(emu, ref)
    assert d.shape == (3, 4, 3) and d.dtype == np.uint8
    assert tuple(d[1, 1]) == (0, 0, 0)  # identical -> black
    assert tuple(d[0, 2]) == (255, 0, 255)  # coverage -> magenta
    small, large = tuple(d[0, 0]), tuple(d[0, 1])
    assert small != (0, 0, 0) and large != (0, 0, 0) and small != large
    assert small[2] > small[0]  # 1 LSB is blue-ish
    assert large[0] > large[2]  # big differences are red-ish


# --- CLI ------------------------------------------------------------------

@pytest.fixture
def moderngl_as_emulator(monkeypatch):
    """Until the emulator exists: a second real moderngl context plays it."""
    import moderngl

    monkeypatch.setattr(
        scene, "_emulator_context",
        lambda: moderngl.create_standalone_context(backend="egl", require=330),
    )


@pytest.mark.gl
def test_cli_identical(moderngl_as_emulator, tmp_path, capsys):
    rc = main(["compare", str(SMOKE), "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "IDENTICAL" in out and "coverage mismatches: 0" in out
    assert "pixels:              1024 (32x32)" in out
    for suffix in ("emulator", "opengl", "diff"):
        assert (tmp_path / f"_cli_smoke_{suffix}.png").is_file()
    # PNGs are upright: the triangle is in GL's bottom half, so in the image's
    # bottom rows; the image's top row is background.
    png = np.asarray(Image.open(tmp_path / "_cli_smoke_opengl.png"))
    assert png.shape == (32, 32, 4)
    assert not png[:8].any()
    assert (png[-10:-4, 14:18] == (255, 0, 0, 255)).all()  # GL rows 4..9
    assert not png[-1].any()  # the triangle starts above GL row 1
    diff = np.asarray(Image.open(tmp_path / "_cli_smoke_diff.png"))
    assert diff.shape == (32 + compare.LEGEND_HEIGHT, compare.LEGEND_WIDTH, 3) and not diff[:32].any()


@pytest.mark.gl
def test_cli_json(moderngl_as_emulator, tmp_path, capsys):
    rc = main(["compare", str(SMOKE), "--out", str(tmp_path), "--json"])
    r = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert r["identical"] is True and r["scene"] == "_cli_smoke" and r["pixels"] == 1024
    assert set(r["images"]) == {"emulator", "opengl", "diff"}


def test_cli_different_exits_1(monkeypatch, tmp_path, capsys):
    emu, ref = blank(), blank()
    emu[1, 2] = (0, 3, 0, 255)
    monkeypatch.setattr(compare, "render_both", lambda module: (emu, ref))
    rc = main(["compare", str(SMOKE), "--out", str(tmp_path), "--json"])
    r = json.loads(capsys.readouterr().out)
    assert rc == 1
    assert r["identical"] is False and r["coverage_mismatches"] == 1
    assert r["max_diff_at"] == {"x": 2, "y": 1, "emulator": [0, 3, 0, 255], "reference": [0, 0, 0, 0]}
    d = np.asarray(Image.open(tmp_path / "_cli_smoke_diff.png"))
    assert tuple(d[3 - 1 - 1, 2]) == (255, 0, 255)  # flipped: GL row 1 of 3 is image row 1
    assert (d[3:, :, :] == (255, 0, 255)).all(axis=2).sum() == 12 * 12   # the legend's coverage swatch


@pytest.mark.gl
def test_cli_all(moderngl_as_emulator, tmp_path, capsys):
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    shutil.copy(SMOKE, scenes / "a_smoke.py")
    (scenes / "b_broken.py").write_text("def render(ctx):\n    raise RuntimeError('boom')\n")
    rc = main(["compare", "--all", str(scenes), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert rc == 2
    assert "a_smoke" in captured.out and "IDENTICAL" in captured.out
    assert "b_broken" in captured.out and "ERROR" in captured.out and "boom" in captured.err
    assert (tmp_path / "out" / "a_smoke_diff.png").is_file()


def test_cli_missing_scene_exits_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "pipeline", "compare", str(tmp_path / "nope.py"), "--out", str(tmp_path)],
        cwd=REPO, capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert "scene file not found" in proc.stderr


def test_cli_scene_without_render_exits_2(tmp_path, capsys):
    bad = tmp_path / "no_render.py"
    bad.write_text("X = 1\n")
    assert main(["compare", str(bad), "--out", str(tmp_path)]) == 2
    assert "defines no render(ctx)" in capsys.readouterr().err


def test_load_scene_registers_module():
    m1 = scene.load_scene(SMOKE)
    assert sys.modules[m1.__name__] is m1
    assert m1.__name__.startswith("_scene__cli_smoke_")
    assert scene.load_scene(SMOKE) is m1
    assert scene.load_scene(SMOKE, reload=True) is not m1
    assert scene.background_of(m1) == (0, 0, 0, 0)
