"""The README's tutorial works as written: its my_shaders.py and my_scene.py, copied into a folder of their
own, are drawn by `python -m pipeline compare` (run from another folder) identically on the emulator and on
llvmpipe, which draws the shaders' translation; `python -m pipeline glsl` prints that translation."""
import re
import subprocess
import sys

import pytest

from tests.helpers import REPO


def _tutorial_files():
    text = (REPO / "README.md").read_text()
    blocks = re.findall(r"```python\n(# (my_\w+\.py)\n.*?)```", text, re.S)
    return {name: source for source, name in blocks}


def test_the_tutorial_has_its_two_files():
    assert set(_tutorial_files()) == {"my_shaders.py", "my_scene.py"}


@pytest.mark.gl
def test_tutorial_scene_is_drawn_identically_from_any_folder(tmp_path):
    folder = tmp_path / "tutorial"
    folder.mkdir()
    for name, source in _tutorial_files().items():
        (folder / name).write_text(source)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    run = lambda *args: subprocess.run([sys.executable, "-m", "pipeline", *args], cwd=elsewhere,
                                       capture_output=True, text=True, timeout=600)
    compared = run("compare", str(folder / "my_scene.py"), "--out", str(tmp_path / "out"))
    assert compared.returncode == 0, compared.stdout + compared.stderr
    translated = run("glsl", f"{folder / 'my_shaders.py'}:vertex", f"{folder / 'my_shaders.py'}:fragment")
    assert translated.returncode == 0, translated.stderr
    assert translated.stdout.count("#version 330") == 2 and "uniform float time;" in translated.stdout
