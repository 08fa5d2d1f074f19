"""One Python source for both pipelines: llvmpipe draws the Python shaders' GLSL translation
(pipeline.glsl_source) byte for byte as it draws their hand-written twins (glsl_reference/ and the scenes'
GLSL), for the library shaders and every conformance scene."""
import importlib
import sys

import numpy as np
import pytest

from pipeline.tools import fuzz
from pipeline.tools import scene as scenes
from pipeline.tools.reference import create_context, reset_state
from tests.helpers import SCENES as SCENES_DIR

SCENES = sorted(p for p in SCENES_DIR.glob("*.py") if not p.name.startswith("_"))


TRANSLATED = []   # the shader pairs drawn through their translation


def _translated_pair(ctx, python=None, glsl=None, **kwargs):
    TRANSLATED.append(python)
    return scenes.program_pair(ctx, python=python, **kwargs)


def _translated_library_program(ctx, name, **kwargs):
    module = importlib.import_module(f"shaders.{name}")
    return _translated_pair(ctx, python=(module.vertex, module.fragment), **kwargs)


def _draw_on_llvmpipe(module):
    ctx = create_context()
    reset_state(ctx)
    with ctx:
        return scenes.framebuffer_to_array(module.render(ctx))


@pytest.mark.gl
@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_translation_draws_as_the_hand_written_glsl(path, monkeypatch):
    module = scenes.load_scene(path)
    twins = _draw_on_llvmpipe(module)
    TRANSLATED.clear()
    for user in (module, sys.modules.get("_scene_helpers"), fuzz):   # where scenes find their programs
        for name, replacement in (("program_pair", _translated_pair), ("library_program", _translated_library_program)):
            if getattr(user, name, None) is getattr(scenes, name):
                monkeypatch.setattr(user, name, replacement)
    translated = _draw_on_llvmpipe(module)
    assert TRANSLATED and None not in TRANSLATED
    assert np.array_equal(translated, twins), f"{np.count_nonzero((translated != twins).any(axis=2))} pixels differ"
