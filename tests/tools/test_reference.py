"""The OpenGL reference context (Mesa llvmpipe over headless EGL).

The real-context tests must FAIL, never skip, when EGL/Mesa is missing."""

import sys
import warnings

import numpy as np
import pytest

from pipeline.tools import reference
from pipeline.tools.reference import NotLlvmpipeWarning, ReferenceUnavailable


def test_missing_library_raises_reference_unavailable(monkeypatch):
    import moderngl

    def fail(**kwargs):
        raise Exception("libEGL.so not loaded")  # what glcontext raises

    monkeypatch.setattr(reference, "_context", None)
    monkeypatch.setattr(moderngl, "create_standalone_context", fail)
    with pytest.raises(ReferenceUnavailable) as info:
        reference.create_context()
    msg = str(info.value)
    assert isinstance(info.value, RuntimeError)
    assert "libEGL.so not loaded" in msg
    assert "apt-get install" in msg
    for pkg in ("libegl1", "libegl-mesa0", "libgl1", "libgl1-mesa-dri"):
        assert pkg in msg
    assert info.value.__cause__ is not None


def test_no_device_raises_reference_unavailable(monkeypatch):
    import moderngl

    def fail(**kwargs):
        raise Exception("requested device index 0, but found 0 devices")

    monkeypatch.setattr(reference, "_context", None)
    monkeypatch.setattr(moderngl, "create_standalone_context", fail)
    with pytest.raises(ReferenceUnavailable, match="found 0 devices"):
        reference.create_context()


def test_moderngl_import_error_raises_reference_unavailable(monkeypatch):
    monkeypatch.setattr(reference, "_context", None)
    monkeypatch.setitem(sys.modules, "moderngl", None)  # makes `import moderngl` fail
    with pytest.raises(ReferenceUnavailable, match="cannot import moderngl"):
        reference.create_context()


def test_non_llvmpipe_renderer_warns(monkeypatch):
    import moderngl

    class FakeContext:
        info = {"GL_RENDERER": "softpipe"}
        gc_mode = None

    monkeypatch.setattr(reference, "_context", None)
    monkeypatch.setattr(moderngl, "create_standalone_context", lambda **kw: FakeContext())
    with pytest.warns(NotLlvmpipeWarning, match="softpipe"):
        ctx = reference.create_context()
    assert isinstance(ctx, FakeContext)


@pytest.mark.gl
def test_real_context_is_llvmpipe_and_cached():
    with warnings.catch_warnings():
        warnings.simplefilter("error", NotLlvmpipeWarning)
        ctx = reference.create_context()
    assert "llvmpipe" in ctx.info["GL_RENDERER"]
    assert ctx.version_code >= 330
    assert reference.create_context() is ctx


@pytest.mark.gl
def test_real_context_draws_a_triangle():
    ctx = reference.create_context()
    reference.reset_state(ctx)
    prog = ctx.program(
        vertex_shader="#version 330\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n",
        fragment_shader="#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0, 0.5, 0.0, 1.0); }\n",
    )
    vbo = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1], dtype="f4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    fbo = ctx.simple_framebuffer((16, 16))
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao.render()
    img = np.frombuffer(fbo.read(components=4), dtype=np.uint8).reshape(16, 16, 4)
    # lower-left half (x + y < 15) covered, upper-right corner not
    assert tuple(img[0, 0]) == (255, 128, 0, 255)
    assert tuple(img[15, 15]) == (0, 0, 0, 0)
    covered = np.any(img != 0, axis=2)
    ys, xs = np.mgrid[0:16, 0:16]
    assert covered[xs + ys < 15].all()
    assert not covered[xs + ys > 15].any()
    for obj in (vao, vbo, prog, fbo):
        obj.release()
