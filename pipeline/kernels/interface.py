"""The stage loops' argument lists, declared once. From each declaration come the loop's parameter list
(in the generated source), its Numba signature (compiled when the program is made, so shader errors are
reported at link time, as GL does, and a warm start loads the cached build), and the Python function that
calls it (generated too, so the call can never drift from the loop).

Names: every identifier the generated code derives from a shader's interface (its attributes, uniforms,
inputs) is `user_<kind><index>` and carries no name of the user's; no template identifier starts with
`user_` (checked by `check_template`). So a uniform called `t`, `width` or `color` cannot meet a loop
variable of that name. Likewise the names the fragment loop generates per varying component k (its plane,
span array and value) are `component<k>_<kind>`, a prefix no template uses: generated names cannot meet the
template's own locals either (bare `dx{k}`, `dy{k}` once did: component 20's dx20, dy20 were the
triangle's setup deltas, and every later component was interpolated with the clobbered ones)."""
import re
from dataclasses import dataclass

import numba
import numpy as np

from ..shading.types import SAMPLERS

USER_PREFIX = "user_"


def user_name(kind, index):
    """The generated code's name for the index-th shader variable of a kind (attribute, uniform, input...)."""
    return f"{USER_PREFIX}{kind}{index}"


COMPONENT_PREFIX = "component"


def component_name(kind, k):
    """The fragment loop's name for varying component k's `kind` (a0, dadx, dady: its plane; span, value)."""
    return f"{COMPONENT_PREFIX}{k}_{kind}"


def check_template(source):
    """A stage-loop template may not use the names reserved for shader variables and varying components."""
    reserved = sorted(set(re.findall(rf"\b(?:{USER_PREFIX}|{COMPONENT_PREFIX}\d)\w*", source)))
    assert not reserved, f"a stage-loop template uses the reserved names {reserved}"
    return source


def array(dtype, ndim=1):
    return numba.types.Array(numba.from_dtype(np.dtype(dtype)), ndim, "C")


def storage_array(variable):
    """A shader variable's storage: its components, flat, int32 for int and bool, float32 otherwise."""
    return array(np.int32 if variable.is_integer else np.float32)


INT, BOOL, FLOAT = numba.types.int64, numba.types.boolean, numba.types.float32


@dataclass(frozen=True)
class Parameter:
    name: str        # in the generated loop
    type: object     # its Numba type
    source: str      # the expression the generated caller passes, over the caller's own parameters


class KernelInterface:
    """One stage loop's parameters, in order, and what is generated from them."""

    def __init__(self, name, caller_parameters, parameters):
        self.name = name
        self.caller_parameters = caller_parameters
        self.parameters = parameters

    @property
    def parameter_list(self):
        return ", ".join(p.name for p in self.parameters)

    @property
    def signature(self):
        return tuple(p.type for p in self.parameters)

    def caller(self):
        """`call(kernel, <caller parameters>)`: calls the loop with every argument from its source."""
        source = (f"def call_{self.name}(kernel, {', '.join(self.caller_parameters)}):\n"
                  f"    return kernel({', '.join(p.source for p in self.parameters)})\n")
        namespace = {}
        exec(compile(source, f"<caller of {self.name}>", "exec"), namespace)
        return namespace[f"call_{self.name}"]


def uniform_parameters(shader):
    """A shader's uniforms: each one's flat storage, or for a sampler the three arrays of its TextureView."""
    from ..sampling.binding import texel_dtype
    parameters = []
    for i, variable in enumerate(shader.uniforms):
        if variable.type in SAMPLERS:
            parameters += [Parameter(user_name("texels", i), array(texel_dtype(variable.type)), f"uniforms[{i}].texels"),
                           Parameter(user_name("texture", i), array(np.int32), f"uniforms[{i}].ints"),
                           Parameter(user_name("texture_floats", i), array(np.float32), f"uniforms[{i}].floats")]
        else:
            parameters.append(Parameter(user_name("uniform", i), storage_array(variable), f"uniforms[{i}]"))
    return parameters


def vertex_kernel(program):
    """run_vertex_shader: shades every (instance, vertex) slot of a batch (see vertex_loop)."""
    shader = program.vertex
    parameters = [Parameter("n_slots", INT, "batch.n_slots"),
                  Parameter("n_per_instance", INT, "batch.n_per_instance"),
                  Parameter("first_instance", INT, "batch.first_instance"),
                  Parameter("vertex_ids", array(np.int32), "batch.vertex_ids")]
    for i, variable in enumerate(shader.attributes):  # the attribute's rows, and its divisor (0: per vertex)
        parameters += [Parameter(user_name("attribute", i), storage_array(variable), f"attributes[{i}][0]"),
                       Parameter(user_name("divisor", i), INT, f"attributes[{i}][1]")]
    parameters += uniform_parameters(shader)
    parameters += [Parameter("scale", array(np.float32), "scale"),
                   Parameter("translate", array(np.float32), "translate"),
                   Parameter("clip_planes", INT, "clip_planes"),
                   Parameter("out_positions", array(np.float32), "out.positions"),
                   Parameter("out_varyings", array(np.float32), "out.varyings"),
                   Parameter("out_window", array(np.float32, 2), "out.window"),
                   Parameter("out_codes", array(np.int32), "out.codes"),
                   Parameter("out_point_sizes", array(np.float32), "out.point_sizes")]
    return KernelInterface("run_vertex_shader", ["batch", "attributes", "uniforms", "scale", "translate",
                                                 "clip_planes", "out"],
                           parameters)


def fragment_kernel(program, layout, history=False):
    """run_fragment_stage: rasterizes the triangles (or points: rows (v, v, v); lines: rows (v0, v1, v1)) and runs
    the fragment stage (see fragment_loop), into colour attachments of the formats `layout`
    (fragment.render_targets.RenderTarget each). The pixel-history variant (`history`) also takes the watched
    pixels, the arrays it records their fragments in (kernels/history.py) and each row's (primitive, instance)."""
    parameters = [Parameter("triangles", array(np.int32, 2), "triangles"),
                  Parameter("through_pipeline", array(np.bool_), "through_pipeline"),
                  Parameter("window", array(np.float32, 2), "window"),
                  Parameter("varyings", array(np.float32, 2), "varyings")]
    parameters += uniform_parameters(program.fragment)
    parameters += [Parameter(f"color{i}", array(*target.kernel_array), f"colors[{i}]")
                   for i, target in enumerate(layout)]
    parameters += [Parameter("point_sizes", array(np.float32), "point_sizes"),
                   Parameter("point_size", FLOAT, "state.point_size"),
                   Parameter("per_vertex_point_size", BOOL, "state.per_vertex_point_size"),
                   Parameter("line_width", INT, "state.line_width"),
                   Parameter("line_facing", array(np.bool_), "line_facing"),
                   Parameter("target_width", INT, "size[0]"),
                   Parameter("target_height", INT, "size[1]"),
                   Parameter("depth", array(np.uint32, 2), "depth"),
                   Parameter("scissor", array(np.int32), "state.scissor"),
                   Parameter("color_masks", array(np.uint32), "state.color_write_masks"),
                   Parameter("blending", BOOL, "state.blending"),
                   Parameter("blend_state", array(np.int32), "state.blend_state"),
                   Parameter("cull_mode", INT, "state.cull_mode"),
                   Parameter("front_is_ccw", BOOL, "state.front_is_ccw"),
                   Parameter("depth_test", BOOL, "state.depth_test"),
                   Parameter("depth_function", INT, "state.depth_function"),
                   Parameter("depth_write", BOOL, "state.depth_write"),
                   Parameter("polygon_offset", BOOL, "state.polygon_offset"),
                   Parameter("offset_units", FLOAT, "state.offset_units"),
                   Parameter("offset_factor", FLOAT, "state.offset_factor"),
                   Parameter("depth_low", FLOAT, "state.depth_bounds[0]"),
                   Parameter("depth_high", FLOAT, "state.depth_bounds[1]"),
                   Parameter("first_provoking", BOOL, "state.first_provoking"),
                   Parameter("n_threads", INT, "n_threads")]
    callers = ["triangles", "through_pipeline", "window", "varyings", "point_sizes", "line_facing", "uniforms",
               "colors", "size", "depth", "state", "n_threads"]
    if history:
        parameters += [Parameter("history_index", array(np.int32, 2), "history.index"),
                       Parameter("history_records", array(np.float64, 3), "history.records"),
                       Parameter("history_counts", array(np.int64), "history.counts"),
                       Parameter("primitive_ids", array(np.int32, 2), "history.primitive_ids")]
        callers.append("history")
    return KernelInterface("run_fragment_stage", callers, parameters)
