"""Uniform arrays and struct uniforms behave as moderngl's: an array named without [0], array_length, dimension
per element, .value a list of elements, write(bytes) of every element, packed; a struct uniform is its
members, each a uniform named as OpenGL names it (sun.material.shine, lamps[1].colour)."""
import numpy as np
import pytest

from pipeline.tools.scene import load_scene
from tests.helpers import SCENES, on_both

ARRAYS = load_scene(SCENES / "arrays.py")
STRUCTS = load_scene(SCENES / "struct_uniforms.py")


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


@pytest.mark.gl
def test_struct_uniforms_are_their_members_as_in_moderngl():
    def members(ctx):
        from pipeline.tools.scene import program_pair
        prog = program_pair(ctx, python=(STRUCTS.vertex, STRUCTS.fragment),
                            glsl=(STRUCTS.VERTEX_GLSL, STRUCTS.FRAGMENT_GLSL))
        prog["sun.bands"].value = 7
        prog["sun.enabled"].value = True
        prog["lamps[1].colour"].value = (0.5, 0.25, 1.0)
        names = sorted(name for name in prog if "." in name)
        return names, [(prog[n].dimension, prog[n].array_length) for n in names], \
            prog["sun.bands"].value, prog["sun.enabled"].value, prog["lamps[1].colour"].value

    emulated, expected = on_both(members)
    assert emulated == expected


@pytest.mark.gl
def test_integer_uniforms_and_attributes_as_in_moderngl():
    """uint, ivec3, uvec2, bvec3 and ivec2[2] uniforms read back as moderngl reads them (a uint above 2**31 as
    itself, bools as bools); uint and ivec2 attributes take moderngl's 'u' and 'i' formats."""
    scene = load_scene(SCENES / "integer_vectors.py")

    def members(ctx):
        from pipeline.tools.scene import program_pair
        prog = program_pair(ctx, python=(scene.vertex, scene.fragment), glsl=(scene.VERTEX_GLSL, scene.FRAGMENT_GLSL))
        prog["u_seed"].value = 4000000000
        prog["u_offset"].value = (-7, 11, 1 << 30)
        prog["u_mask"].write(np.array([0xFFFFFFFF, 3], "u4").tobytes())
        prog["u_flags"].value = (False, True, True)
        prog["u_steps"].value = [(3, -9), (-100, 5)]
        uniforms = [(name, prog[name].dimension, prog[name].array_length, prog[name].value, prog[name].read())
                    for name in ("u_seed", "u_offset", "u_mask", "u_flags", "u_steps")]
        return uniforms, [(name, prog[name].shape, prog[name].dimension) for name in ("in_id", "in_cell")]

    emulated, expected = on_both(members)
    assert emulated == expected
