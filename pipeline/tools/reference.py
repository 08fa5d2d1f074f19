"""The reference side: a real OpenGL 3.3 context from Mesa's llvmpipe.

``create_context()`` returns a headless moderngl context on EGL. Creating EGL
contexts again and again is slow and leaks driver state, so there is ONE
context per process: every call returns the same shared ``moderngl.Context``
(like ``moderngl.create_context()`` returns the default one), and makes it
the current GL context: moderngl sends GL calls to whichever context was
created or entered last, so code that also makes other moderngl contexts must
call ``create_context()`` again (or use ``with ctx:``) before drawing. Do not
``release()`` it; release the objects you made instead, or just drop them:
its ``gc_mode`` is ``"auto"``, so moderngl objects are released when they are
garbage collected. ``reset_state(ctx)`` puts the fixed-function state back to
moderngl's defaults (``pipeline.scene.render_both`` does so before each scene).

If EGL or Mesa is missing, ``ReferenceUnavailable`` says what to install.
"""

from __future__ import annotations

import os
import warnings

__all__ = [
    "APT_PACKAGES",
    "INSTALL_HINT",
    "NotLlvmpipeWarning",
    "ReferenceUnavailable",
    "create_context",
    "reset_state",
]

# Debian 12 packages moderngl's EGL backend needs (see the Makefile for why).
APT_PACKAGES = ("libegl1", "libegl-mesa0", "libgl1", "libgl1-mesa-dri")
INSTALL_HINT = "apt-get install -y " + " ".join(APT_PACKAGES)

_MESA_EGL_VENDOR = "/usr/share/glvnd/egl_vendor.d/50_mesa.json"

_context = None  # the shared moderngl.Context, once created


class ReferenceUnavailable(RuntimeError):
    """No headless Mesa OpenGL context could be created."""


class NotLlvmpipeWarning(UserWarning):
    """The reference context is not Mesa llvmpipe; pixels may not match."""


def _prefer_llvmpipe_env() -> None:
    # Ask Mesa for its software rasteriser even on a machine with a GPU (or
    # with another vendor's EGL installed). setdefault: the user may override.
    os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
    os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
    if os.path.exists(_MESA_EGL_VENDOR):
        os.environ.setdefault("__EGL_VENDOR_LIBRARY_FILENAMES", _MESA_EGL_VENDOR)


def _unavailable(what: str, exc: BaseException) -> ReferenceUnavailable:
    return ReferenceUnavailable(
        f"{what}: {type(exc).__name__}: {exc}\n"
        f"The reference renderer needs Mesa's EGL and llvmpipe. On Debian 12 run\n"
        f"    {INSTALL_HINT}\n"
        f"(as root; `make test` does this), and `pip install -r requirements.txt` "
        f"for moderngl/glcontext."
    )


def create_context():
    """Return the process-wide headless moderngl context (EGL, GL 3.3+).

    Raises ReferenceUnavailable when moderngl, EGL or Mesa is missing; warns
    NotLlvmpipeWarning when the renderer is not llvmpipe.
    """
    global _context
    if _context is not None:
        _make_current(_context)
        return _context
    try:
        import moderngl
    except ImportError as exc:
        raise _unavailable("cannot import moderngl", exc) from exc

    _prefer_llvmpipe_env()
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as exc:  # glcontext raises bare Exception ("libEGL.so not loaded", ...)
        raise _unavailable("cannot create a headless EGL OpenGL 3.3 context", exc) from exc

    renderer = str(ctx.info.get("GL_RENDERER", "?"))
    if "llvmpipe" not in renderer:
        warnings.warn(
            f"reference OpenGL renderer is {renderer!r}, not Mesa llvmpipe; "
            f"comparisons may differ for reasons unrelated to the emulator",
            NotLlvmpipeWarning,
            stacklevel=2,
        )
    ctx.gc_mode = "auto"
    _context = ctx
    return ctx


def _make_current(ctx) -> None:
    # moderngl does not switch GL contexts per call: GL commands go to the
    # context that is current on this thread, which is the most recently
    # created (or entered) one. Entering makes ours current again.
    enter = getattr(ctx, "__enter__", None)
    if enter is not None:
        enter()


def reset_state(ctx) -> None:
    """Put a moderngl context's global state back to moderngl's defaults."""
    import moderngl

    ctx.enable_only(moderngl.NOTHING)
    ctx.blend_func = moderngl.DEFAULT_BLENDING
    ctx.blend_equation = moderngl.FUNC_ADD
    ctx.depth_func = "<"
    ctx.front_face = "ccw"
    ctx.cull_face = "back"
    ctx.wireframe = False
    ctx.point_size = 1.0
    ctx.line_width = 1.0
    ctx.polygon_offset = (0.0, 0.0)
    ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION
    ctx.depth_clamp_range = None
    ctx.clear_samplers()                     # sampler objects left on units would override textures' state
