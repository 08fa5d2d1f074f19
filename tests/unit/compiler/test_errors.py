"""Shaders that cannot be compiled or linked get a ShaderCompileError naming the user's file and line."""
import pytest

import pipeline
import shaders.color as color
from pipeline import ShaderCompileError
from tests.shaders_for_tests import broken


BROKEN_FILE = broken.__file__


@pytest.fixture
def ctx():
    return pipeline.create_context()


REFUSED_IN_THE_SOURCE = [
    ("fragment_imports_math", 27, "import: a shader cannot import"),
    ("fragment_reads_undefined_name", 32, "name 'undefined_name' is not defined"),
    ("fragment_calls_recursive_helper", 36, "recursion is not allowed in a shader \\(halve -> halve\\)"),
    ("fragment_calls_mutually_recursive_helpers", 44,
     "recursion is not allowed in a shader \\(ping -> pong -> ping\\)"),
]


@pytest.mark.parametrize("debug", [False, True], ids=["compiled", "debug"])
@pytest.mark.parametrize("fragment, line, reason", REFUSED_IN_THE_SOURCE)
def test_refused_with_file_and_line(fragment, line, reason, debug):
    """Mistakes Numba reports without a line, or (recursion) compiles into a kernel that its cache cannot
    restore (issue 13)."""
    ctx = pipeline.create_context(debug=debug)
    with pytest.raises(ShaderCompileError, match=reason) as error:
        ctx.program(vertex_shader=broken.vertex, fragment_shader=getattr(broken, fragment))
    assert f"{BROKEN_FILE}:{line}:" in str(error.value)


@pytest.mark.parametrize("fragment, line, reason", [
    ("fragment_adds_vec3_to_vec4", 10, "vec3 \\+ vec4"),
    ("fragment_unknown_swizzle", 15, "xyq"),
])
def test_shader_compile_error_names_file_and_line(ctx, fragment, line, reason):
    with pytest.raises(ShaderCompileError, match=reason) as error:
        ctx.program(vertex_shader=broken.vertex, fragment_shader=getattr(broken, fragment))
    assert f"{BROKEN_FILE}:{line}:" in str(error.value)
    assert "Failed in nopython mode" not in str(error.value)


def test_link_error_unknown_varying(ctx):
    with pytest.raises(ShaderCompileError, match="v_normal"):
        ctx.program(vertex_shader=broken.vertex, fragment_shader=broken.fragment_reads_unknown_varying)


def test_an_unknown_built_in_input_is_named(ctx):
    with pytest.raises(ShaderCompileError, match="gl_SampleID is not a built-in input of a fragment shader the "
                                                 "emulator has .it has gl_FragCoord, gl_FrontFacing, gl_PointCoord"):
        ctx.program(vertex_shader=broken.vertex, fragment_shader=broken.fragment_reads_sample_id)


def test_missing_annotation(ctx):
    with pytest.raises(ShaderCompileError, match="v_color.*annotation"):
        ctx.program(vertex_shader=broken.vertex, fragment_shader=broken.fragment_without_annotation)


def test_glsl_source_given_to_emulator(ctx):
    with pytest.raises(ShaderCompileError, match="Python function"):
        ctx.program(vertex_shader="#version 330\nvoid main(){}", fragment_shader=color.fragment)
