"""The type checker (compiler/typecheck.py) refuses what is not GLSL before Numba sees it, in both modes,
with `file:line: in vertex|fragment shader NAME: what is wrong` and the source line."""
import linecache

import numpy as np
import pytest

import pipeline
from pipeline import ShaderCompileError
from pipeline.compiler import typecheck
from pipeline.compiler.interface import describe
from pipeline.compiler.transform import transform
from tests.shaders_for_tests import int_to_float, mistakes


def _program(ctx, name):
    if name.startswith("vertex"):
        return ctx.program(vertex_shader=getattr(mistakes, name), fragment_shader=mistakes.fragment_prints)
    return ctx.program(vertex_shader=mistakes.vertex, fragment_shader=getattr(mistakes, name))


@pytest.mark.parametrize("debug", [False, True], ids=["compiled", "debug"])
@pytest.mark.parametrize("name", sorted(mistakes.MISTAKES))
def test_mistake_is_refused_with_file_and_line(name, debug):
    line, reason = mistakes.MISTAKES[name]
    kind = name.split("_")[0]
    with pytest.raises(ShaderCompileError, match=reason) as error:
        _program(pipeline.create_context(debug=debug), name)
    first, source = str(error.value).splitlines()[:2]
    assert first.startswith(f"{mistakes.__file__}:{line}: in {kind} shader {name}: ")
    assert source.strip() == linecache.getline(mistakes.__file__, line).strip()


def test_a_call_that_is_not_shader_code_runs_in_debug_mode_only():
    with pytest.raises(ShaderCompileError, match="runs only in debug mode"):
        _program(pipeline.create_context(), "fragment_prints")
    _program(pipeline.create_context(debug=True), "fragment_prints")


def test_an_int_next_to_a_float_is_converted_as_in_glsl():
    """`x * i` with an int i is float32 arithmetic (GLSL converts i to float), not the float64 Numba makes of
    float32 * int64: the compiled shader's output is the float32 sum, worked out here step by step."""
    interface = describe(int_to_float.fragment, "fragment")
    shader = transform(int_to_float.fragment, "fragment", "test_int_to_float_fragment",
                       typecheck.check(interface))
    colour, alive = shader(np.float32(0.7), 13)
    step_size = np.float32(0.7) / np.float32(3.0)
    total, wide = np.float32(0.0), 0.0
    for i in range(13):
        total += step_size * np.float32(i)
        wide += float(step_size) * i
    assert np.float32(wide) != total  # float64 arithmetic would give another float32
    assert alive and (colour.x, colour.y) == (total, step_size * np.float32(13))
