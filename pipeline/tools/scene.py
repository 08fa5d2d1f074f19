"""Scene files: one drawing, run unchanged on the emulator and on real OpenGL.

A scene is a Python file that defines

    def render(ctx):
        ...            # draw with the moderngl-style API
        return fbo     # the framebuffer to compare

``ctx`` is either the emulator's context (``pipeline.create_context()``) or a
real ``moderngl.Context`` (Mesa llvmpipe, ``pipeline.reference``). ``render``
returns a framebuffer-like object (``.read(components=4)`` and ``.size``), or
a uint8 array of shape (H, W, 4), bottom row first as ``fbo.read`` gives it.

Shaders differ between the two sides: the emulator runs Python functions, GL
runs GLSL. Scenes pick them with

    library_program(ctx, "NAME")    # shaders/NAME.py <-> glsl_reference/NAME.{vert,frag}
    program_pair(ctx, python=(vertex_fn, fragment_fn))    # OpenGL draws their translation
    program_pair(ctx, python=(vertex_fn, fragment_fn), glsl=(vert_src, frag_src))

Optional module-level settings:

    BACKGROUND = (r, g, b, a)   # bytes of the clear colour, default (0, 0, 0, 0);
                                # a pixel equal to it counts as not covered
"""

from __future__ import annotations

import contextlib
import gc
import hashlib
import importlib
import importlib.util
import os
import re
import sys
from pathlib import Path

import numpy as np

__all__ = [
    "DEFAULT_BACKGROUND",
    "background_of",
    "framebuffer_to_array",
    "is_emulator",
    "library_program",
    "load_module",
    "load_scene",
    "program_pair",
    "render_both",
]

REPO_ROOT = Path(__file__).resolve().parents[2]
GLSL_DIR = REPO_ROOT / "glsl_reference"
DEFAULT_BACKGROUND = (0, 0, 0, 0)


def is_emulator(ctx) -> bool:
    """True unless ctx is a real moderngl.Context."""
    try:
        import moderngl
    except ImportError:
        return True
    return not isinstance(ctx, moderngl.Context)


def _source(src) -> str:
    """GLSL given as a string, or as a path (os.PathLike) to read."""
    if isinstance(src, os.PathLike):
        return Path(src).read_text()
    return src


def library_program(ctx, name: str, **kwargs):
    """The library shader NAME: shaders/NAME.py on the emulator,
    glsl_reference/NAME.vert + NAME.frag on OpenGL. kwargs go to ctx.program."""
    if is_emulator(ctx):
        mod = importlib.import_module(f"shaders.{name}")
        return ctx.program(vertex_shader=mod.vertex, fragment_shader=mod.fragment, **kwargs)
    return ctx.program(
        vertex_shader=(GLSL_DIR / f"{name}.vert").read_text(),
        fragment_shader=(GLSL_DIR / f"{name}.frag").read_text(),
        **kwargs,
    )


def program_pair(ctx, python=None, glsl=None, **kwargs):
    """A user-supplied shader pair: python=(vertex_fn, fragment_fn) for the
    emulator, glsl=(vertex_source, fragment_source) for OpenGL (strings or
    paths). Without glsl=, OpenGL draws the Python shaders' translation
    (pipeline.glsl_source). kwargs go to ctx.program."""
    if is_emulator(ctx):
        if python is None:
            raise ValueError("program_pair: this scene gives no Python shaders (python=...) for the emulator")
        vertex_fn, fragment_fn = python
        return ctx.program(vertex_shader=vertex_fn, fragment_shader=fragment_fn, **kwargs)
    if glsl is None:
        if python is None:
            raise ValueError("program_pair: give python=(vertex_fn, fragment_fn), glsl=(vertex, fragment) or both")
        from ..compiler.glsl_writer import glsl_source
        glsl = glsl_source(*python)
    vert, frag = glsl
    return ctx.program(vertex_shader=_source(vert), fragment_shader=_source(frag), **kwargs)


def _module_name(path: Path) -> str:
    """The file's name and a hash of its contents, not of where it is: a scene copied or moved elsewhere
    keeps its module name, so the compiled kernels cached for its shaders still find it."""
    stem = re.sub(r"\W", "_", path.stem)
    digest = hashlib.sha1(path.read_bytes()).hexdigest()[:10]
    return f"_scene_{stem}_{digest}"


def load_scene(path, reload: bool = False):
    """Import a scene file as a module (see load_module); it must define render(ctx)."""
    module = load_module(path, reload, what="scene")
    if not callable(getattr(module, "render", None)):
        sys.modules.pop(module.__name__, None)
        raise ValueError(f"scene {Path(path).resolve()} defines no render(ctx) function")
    return module


def load_module(path, reload: bool = False, what: str = "shader"):
    """Import a Python file as a module, registered in sys.modules under a name made of the file name and a
    hash of its contents. The file's own folder is first on the import path while it loads, so it imports
    the modules beside it (its shaders), not others of the same name. A second call for the same file
    returns the same module unless reload=True."""
    path = Path(path).resolve()
    if not path.is_file():
        raise FileNotFoundError(f"{what} file not found: {path}")
    name = _module_name(path)
    if not reload and name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    sys.path.insert(0, str(path.parent))
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    finally:
        sys.path.remove(str(path.parent))
    return module


def background_of(scene_module) -> tuple[int, int, int, int]:
    bg = tuple(int(v) for v in getattr(scene_module, "BACKGROUND", DEFAULT_BACKGROUND))
    if len(bg) != 4 or not all(0 <= v <= 255 for v in bg):
        raise ValueError(f"BACKGROUND must be four bytes (r, g, b, a), got {bg!r}")
    return bg


def framebuffer_to_array(result) -> np.ndarray:
    """What render(ctx) returned -> uint8 (H, W, 4), bottom row first."""
    if hasattr(result, "read") and hasattr(result, "size"):
        width, height = result.size
        data = result.read(components=4)
        arr = np.frombuffer(bytes(data), dtype=np.uint8)
        if arr.size != width * height * 4:
            raise ValueError(f"framebuffer read gave {arr.size} bytes for size {width}x{height}x4")
        return arr.reshape(height, width, 4).copy()
    arr = np.asarray(result)
    if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 4:
        raise ValueError(
            "render(ctx) must return a framebuffer or a uint8 array of shape (H, W, 4); "
            f"got {type(result).__name__} {getattr(arr, 'dtype', '')} {getattr(arr, 'shape', '')}"
        )
    return np.ascontiguousarray(arr).copy()


def _emulator_context():
    """A fresh emulator context (tests monkeypatch this)."""
    import pipeline

    return pipeline.create_context()


def _reference_context():
    from pipeline.tools import reference

    ctx = reference.create_context()
    reference.reset_state(ctx)
    return ctx


def _current(ctx):
    """`with` this around GL work on a moderngl context: moderngl sends GL
    calls to whichever context was created or entered last, not to ctx."""
    return contextlib.nullcontext() if is_emulator(ctx) else ctx


def render_both(scene_module):
    """Run scene_module.render on a fresh emulator context and on the shared
    OpenGL reference context. Returns (emulator_rgba, reference_rgba), uint8
    arrays (H, W, 4), bottom row first. A path is loaded with load_scene."""
    if isinstance(scene_module, (str, os.PathLike)):
        scene_module = load_scene(scene_module)

    # Reference first: a missing EGL/Mesa fails fast, before kernels compile.
    ref_ctx = _reference_context()
    with _current(ref_ctx):
        result = scene_module.render(ref_ctx)
        reference_rgba = framebuffer_to_array(result)
        del result
        gc.collect()  # gc_mode "auto": releases the scene's GL objects

    emu_ctx = _emulator_context()
    try:
        with _current(emu_ctx):
            result = scene_module.render(emu_ctx)
            emulator_rgba = framebuffer_to_array(result)
            del result
    finally:
        if emu_ctx is not ref_ctx and hasattr(emu_ctx, "release"):
            try:
                emu_ctx.release()
            except Exception:
                pass
        del emu_ctx
        gc.collect()
    return emulator_rgba, reference_rgba
