"""Uniform arrays behave as moderngl's: named without [0], array_length, dimension per element, .value a list
of elements, write(bytes) of every element, packed."""
import numpy as np
import pytest

from pipeline.tools.scene import load_scene
from tests.helpers import SCENES, on_both

ARRAYS = load_scene(SCENES / "arrays.py")


def _program(ctx):
    from pipeline.tools.scene import program_pair
    return program_pair(ctx, python=(ARRAYS.vertex, ARRAYS.fragment), glsl=(ARRAYS.VERTEX_GLSL, ARRAYS.FRAGMENT_GLSL))


@pytest.mark.gl
def test_uniform_arrays_read_and_write_as_in_moderngl():
    def members(ctx):
        prog = _program(ctx)
        prog["light_pos"].value = [(1.0, 2.0, 3.0), (4.0, 5.0, 6.0), (7.0, 8.0, 9.5)]
        prog["weights"].write(np.array([0.5, 0.25, 0.125, 2.0], "f4").tobytes())
        return [(name, prog[name].array_length, prog[name].dimension,
                 np.asarray(prog[name].value, dtype=np.float64).round(6).tolist(), len(prog[name].read()))
                for name in ("light_pos", "light_color", "weights")]

    emulated, expected = on_both(members)
    assert emulated == expected
