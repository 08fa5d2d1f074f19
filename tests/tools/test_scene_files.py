"""Scene files work wherever they are (issue 7): a scene imports the shader module beside it (not one of
the same name from where it is run), keeps working after it is copied or moved (its cached kernels find
its shaders), and `.venv/bin/python` imports the project from any folder (the set-up installs it)."""
import shutil
import subprocess
import sys
import textwrap

import pytest

from tests.helpers import REPO

SHADERS = textwrap.dedent('''
    from pipeline.glsl import *


    def vertex(in_pos: vec2, in_color: vec3) -> {"v_color": vec3}:
        return vec4(in_pos, 0.0, 1.0), in_color


    def fragment(v_color: vec3) -> vec4:
        return vec4(v_color * 0.75, 1.0)
    ''')
GLSL = ('''"#version 330\\nin vec2 in_pos;\\nin vec3 in_color;\\nout vec3 v_color;\\n'''
        '''void main() { gl_Position = vec4(in_pos, 0.0, 1.0); v_color = in_color; }\\n"''',
        '''"#version 330\\nin vec3 v_color;\\nout vec4 f_color;\\nvoid main() { f_color = vec4(v_color * 0.75, 1.0); }\\n"''')
SCENE = textwrap.dedent('''
    import numpy as np
    from pipeline.tools.scene import program_pair
    {shaders_import}

    def render(ctx):
        prog = program_pair(ctx, python=(vertex, fragment), glsl=({glsl_vertex}, {glsl_fragment}))
        rows = np.array([[-0.9, -0.8, 1, 0, 0], [0.8, -0.9, 0, 1, 0], [0.1, 0.9, 0, 0, 1]], "f4")
        vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_color")])
        fbo = ctx.simple_framebuffer((32, 24))
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render()
        return fbo
    ''')


def _compare(scene, cwd, cache):
    environment = {"PIPELINE_CACHE_DIR": str(cache), "NUMBA_CACHE_DIR": str(cache / "numba"), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-m", "pipeline", "compare", str(scene), "--out", str(cache / "out")],
                          cwd=cwd, env=environment, capture_output=True, text=True, timeout=600)


@pytest.mark.gl
def test_scene_imports_its_own_shaders_and_survives_a_move(tmp_path):
    first, moved = tmp_path / "first" / "sub", tmp_path / "moved"
    first.mkdir(parents=True)
    (first / "my_shaders.py").write_text(SHADERS)
    decoy = tmp_path / "first" / "my_shaders.py"   # where the scene is run from: must not be imported
    decoy.write_text("raise ImportError('the decoy my_shaders.py beside the working folder was imported')\n")
    scene_text = SCENE.format(shaders_import="from my_shaders import vertex, fragment", glsl_vertex=GLSL[0],
                              glsl_fragment=GLSL[1])
    (first / "scene.py").write_text(scene_text)
    inline = first / "inline.py"   # shaders in the scene file itself
    inline.write_text(SHADERS + SCENE.format(shaders_import="", glsl_vertex=GLSL[0], glsl_fragment=GLSL[1]))
    cache = tmp_path / "cache"
    for scene in ("scene.py", "inline.py"):
        run = _compare(first / scene, tmp_path / "first", cache)
        assert run.returncode == 0, run.stdout + run.stderr
    shutil.move(str(first), str(moved))   # the kernels are cached now; the scenes are elsewhere
    shutil.copy(moved / "inline.py", tmp_path / "copied_inline.py")
    for scene in (moved / "scene.py", moved / "inline.py", tmp_path / "copied_inline.py"):
        run = _compare(scene, tmp_path, cache)
        assert run.returncode == 0, f"{scene}:\n{run.stdout}{run.stderr}"


def test_the_project_imports_from_any_folder(tmp_path):
    run = subprocess.run([sys.executable, "-c", "import pipeline, pipeline.tools.scene, shaders.color; "
                          "print(pipeline.__file__)"], cwd=tmp_path, env={"PATH": "/usr/bin:/bin"},
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == str(REPO / "pipeline" / "__init__.py")
