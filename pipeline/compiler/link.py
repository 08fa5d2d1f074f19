"""Linking a vertex and a fragment shader into a program: the varyings they share, their uniforms."""
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..shading.qualifiers import INTERPOLATION_CODES
from .errors import ShaderCompileError
from .interface import ShaderInterface, describe


@dataclass
class Program:
    vertex: ShaderInterface
    fragment: ShaderInterface
    varyings: list                # the vertex outputs, in order; each component one column of the arrays
    uniforms: dict                # name -> Variable (vertex and fragment together)

    @cached_property
    def uniform_structs(self):
        """The @struct classes the uniforms are built from (nested ones too), in a fixed order: the generated
        loops construct them (kernels.vertex_loop), under names made from their index."""
        found = {}

        def add(cls):
            for nested in cls.glsl_nested:
                add(nested)
            found.setdefault(cls.glsl_name, cls)

        for variable in self.vertex.uniforms + self.fragment.uniforms:
            if variable.struct is not None:
                add(variable.struct)
        return list(found.values())

    @cached_property
    def varying_offsets(self):
        offsets, offset = {}, 0
        for variable in self.varyings:
            offsets[variable.name] = offset
            offset += variable.size
        return offsets

    @cached_property
    def varying_width(self):
        return sum(v.size for v in self.varyings)

    @cached_property
    def interpolation_modes(self):
        return np.array([INTERPOLATION_CODES[v.interpolation] for v in self.varyings for _ in range(v.size)],
                        np.int8)


def link(vertex_function, fragment_function):
    vertex = describe(vertex_function, "vertex")
    fragment = describe(fragment_function, "fragment")
    outputs = {v.name: v for v in vertex.outputs}
    for variable in fragment.attributes:
        if variable.name not in outputs:
            raise ShaderCompileError(
                f"link error: fragment shader {fragment.function.__qualname__} ({fragment.location}) reads "
                f"varying {variable.name!r}, which vertex shader {vertex.function.__qualname__} does not "
                f"write (it writes: {', '.join(outputs) or 'nothing'})")
        if outputs[variable.name].type != variable.type:
            raise ShaderCompileError(f"link error: varying {variable.name!r} is {outputs[variable.name].type} "
                                     f"in the vertex shader but {variable.type} in the fragment shader")
    uniforms = {}
    for variable in vertex.uniforms + fragment.uniforms:
        known = uniforms.setdefault(variable.name, variable)
        if known.type != variable.type:
            raise ShaderCompileError(f"link error: uniform {variable.name!r} is {known.type} in one shader "
                                     f"and {variable.type} in the other")
    for variable in vertex.inputs:
        if variable.name in uniforms:
            raise ShaderCompileError(f"link error: {variable.name!r} is both an attribute and a uniform")
    return Program(vertex, fragment, vertex.outputs, uniforms)
