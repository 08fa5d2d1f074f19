"""Test-only helpers: places in the repository, and running one function on the emulator and on OpenGL."""
import gc
from pathlib import Path

import pipeline
from pipeline.tools import reference

REPO = Path(__file__).resolve().parent.parent
SCENES = REPO / "tests" / "scenes"


def on_both(function):
    """(function(emulator context), function(OpenGL context)): a fresh emulator context, then the shared
    llvmpipe context with moderngl's default state, made current while function runs. Tests that call this
    need OpenGL: mark them `gl`."""
    emulated = function(pipeline.create_context())
    ctx = reference.create_context()
    reference.reset_state(ctx)
    with ctx:
        expected = function(ctx)
        gc.collect()   # gc_mode "auto": the GL objects it made are released now, not during a later test
    return emulated, expected
