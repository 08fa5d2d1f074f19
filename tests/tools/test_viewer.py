"""`python -m pipeline view`: the window drawn under a virtual X display (xvfb-run, which `make test` installs),
its three panels against the colours the scene was made to give (tests/tools/mismatch_scenes/arithmetic.py:
the emulator's red is half OpenGL's), and the viewer's edit-and-see and mouse logic without a window."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from pipeline.tools import viewer
from tests.helpers import REPO

ARITHMETIC = REPO / "tests" / "tools" / "mismatch_scenes" / "arithmetic.py"


def _under_x(arguments):
    command = [sys.executable, "-m", "pipeline", "view", *map(str, arguments)]
    if not os.environ.get("DISPLAY"):
        xvfb_run = shutil.which("xvfb-run")
        assert xvfb_run, "xvfb-run is missing: the viewer test needs Debian's xvfb package (make test installs it)"
        command = [xvfb_run, "-a", "-s", "-screen 0 1280x1024x24"] + command
    return subprocess.run(command, cwd=REPO, capture_output=True, text=True, timeout=600)


@pytest.mark.gl
def test_the_window_shows_both_images_and_their_difference(tmp_path):
    shot = tmp_path / "view.png"
    result = _under_x([ARITHMETIC, "--frames", "3", "--screenshot", shot, "--pixel", 5, 9])
    assert result.returncode == 0, result.stderr
    image = np.asarray(Image.open(shot))
    scale = 8                                 # 16x16 scaled 8 times (the most): panels of 128 pixels
    assert image.shape == (128 + viewer.PANEL_HEIGHT, 640, 3)
    top, panels = image[:128], [image[:128, k * 128:(k + 1) * 128].reshape(-1, 3) for k in range(3)]
    pixel = (5 * scale, (15 - 9) * scale)     # the pixel shown (5, 9), inverted, in each panel
    emulator, opengl, difference = (np.unique(p, axis=0) for p in panels)
    assert {tuple(c) for c in emulator} == {(64, 64, 191), (191, 191, 64)}    # v_shade 0.5 times 0.5; inverted
    assert {tuple(c) for c in opengl} == {(128, 64, 191), (127, 191, 64)}
    assert {tuple(c) for c in difference} == {(255, 220, 0), (0, 35, 255)}    # the ramp at 64
    assert (top[pixel[1], pixel[0]] == (191, 191, 64)).all()
    assert (top[pixel[1] - 1, pixel[0]] == (64, 64, 191)).all()


def test_an_edited_scene_is_drawn_again(tmp_path, monkeypatch):
    for name in ("arithmetic.py", "_differing.py"):
        shutil.copy(ARITHMETIC.parent / name, tmp_path / name)
    images = viewer.SceneImages(tmp_path / "arithmetic.py")
    drawn = []
    monkeypatch.setattr(viewer.SceneImages, "draw", lambda self, edited: drawn.append((self.path.read_text(), edited)))
    images.update(wait=True)
    images.update(wait=True)
    assert len(drawn) == 1                     # nothing changed: not drawn again
    source = (tmp_path / "arithmetic.py").read_text().replace("v_shade * 0.5", "v_shade * 0.75")
    (tmp_path / "arithmetic.py").write_text(source)
    os.utime(tmp_path / "arithmetic.py", ns=(0, 10**18))
    images.update(wait=True)
    assert len(drawn) == 2 and "v_shade * 0.75" in drawn[1][0]
    assert drawn[1][1] == {(tmp_path / "arithmetic.py").resolve()}   # only the edited file is imported anew
    images.worker.shutdown()


def test_the_mouse_finds_its_pixel_and_keys_pick_the_panels():
    import glfw
    shown = viewer.Viewer.__new__(viewer.Viewer)
    shown.images = viewer.SceneImages(ARITHMETIC)
    shown.images.emulator = shown.images.reference = np.zeros((16, 100, 4), np.uint8)
    shown.images.difference = np.zeros((16, 100, 3), np.uint8)
    shown.view = 0
    scale, panels = shown.layout()
    assert scale == 1600 // 300 and [name for name, _ in panels] == ["emulator", "opengl", "difference"]
    assert shown.pixel_under(0, 0) == (0, 15)                        # the top-left corner is GL row 15
    assert shown.pixel_under(scale * 101 + 1, scale * 2) == (1, 13)   # the second panel's column 1
    assert shown.pixel_under(scale * 300, 0) is None
    shown.on_key(None, glfw.KEY_TAB, 0, glfw.PRESS, 0)
    assert [name for name, _ in shown.layout()[1]] == ["emulator"] and shown.layout()[0] == 8
    shown.on_key(None, glfw.KEY_3, 0, glfw.PRESS, 0)
    assert [name for name, _ in shown.layout()[1]] == ["difference"]
    shown.images.worker.shutdown()
