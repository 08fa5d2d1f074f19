"""One mistake per shader, each on a line the tests name (MISTAKES: shader -> (line, what the error says))."""
import numpy as np

from pipeline.glsl import *

brightness = 0.5
history = []


def vertex(in_pos: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_pos


def vertex_returns_too_few(in_pos: vec3) -> {"v_color": vec3, "v_uv": vec2}:
    return vec4(in_pos, 1.0), in_pos  # line 15


def vertex_returns_too_many(in_pos: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_pos, in_pos.xy  # line 19


def vertex_returns_wrong_type(in_pos: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_pos.x  # line 23


def fragment_misspelled_uniform(v_color: vec3) -> vec4:
    return vec4(v_color * brightnes, 1.0)  # line 27


def fragment_unknown_function(v_color: vec3) -> vec4:
    return vec4(normalise(v_color), 1.0)  # line 31


def fragment_returns_float(v_color: vec3) -> vec4:
    return v_color.x  # line 35


def fragment_changes_type(v_color: vec3) -> vec4:
    c = 0.5
    c = v_color  # line 40
    return vec4(c, 1.0)


def fragment_list(v_color: vec3) -> vec4:
    weights = [0.1, 0.2]  # line 45
    return vec4(v_color, weights[0])


def fragment_dict(v_color: vec3) -> vec4:
    table = {"r": 0.5}  # line 50
    return vec4(v_color, table["r"])


def fragment_comprehension(v_color: vec3) -> vec4:
    total = sum([v_color[i] for i in range(3)])  # line 55
    return vec4(v_color, total)


def fragment_try(v_color: vec3) -> vec4:
    try:  # line 60
        return vec4(v_color, 1.0)
    except ValueError:
        return vec4(0.0)


def fragment_with(v_color: vec3) -> vec4:
    with open("x"):  # line 67
        pass
    return vec4(v_color, 1.0)


def fragment_lambda(v_color: vec3) -> vec4:
    half = lambda x: x * 0.5  # line 73
    return vec4(half(v_color), 1.0)


def fragment_generator(v_color: vec3) -> vec4:
    total = sum(v_color[i] for i in range(3))  # line 78
    return vec4(v_color, total)


def fragment_numpy_call(v_color: vec3) -> vec4:
    return vec4(v_color, np.sin(v_color.x))  # line 83


def fragment_reads_list_global(v_color: vec3) -> vec4:
    return vec4(v_color, history)  # line 87


def fragment_divides_ints(v_color: vec3, *, count: int) -> vec4:
    return vec4(v_color, float(count / 2))  # line 91


def fragment_imports(v_color: vec3) -> vec4:
    import math  # line 95
    return vec4(v_color, math.pi)


def fragment_float_condition(v_color: vec3) -> vec4:
    if v_color.x:  # line 100
        discard()
    return vec4(v_color, 1.0)


def fragment_no_return_at_end(v_color: vec3) -> vec4:
    if v_color.x > 0.5:
        return vec4(v_color, 1.0)  # line 107


def fragment_wrong_builtin_arguments(v_color: vec3) -> vec4:
    return vec4(v_color, dot(v_color, 1.0))  # line 111


def fragment_prints(v_color: vec3) -> vec4:
    history.append(v_color)  # line 115
    return vec4(v_color, 1.0)


def fragment_array_index_outside(v_color: vec3, *, weights: array(float, 3)) -> vec4:
    return vec4(v_color, weights[3])  # line 120


def fragment_array_of_wrong_length(v_color: vec3) -> vec4:
    w = array(float, 3)(0.5, 0.25)  # line 124
    return vec4(v_color, w[0])


def fragment_mixes_int_and_uint(v_color: vec3, *, count: int, seed: uint) -> vec4:
    return vec4(v_color, float(count + seed))  # line 129


def fragment_divides_ivecs(v_color: vec3, *, cells: ivec2) -> vec4:
    return vec4(v_color, float((cells / 2).x))  # line 133


def fragment_shifts_scalar_by_vector(v_color: vec3, *, cells: ivec2) -> vec4:
    return vec4(v_color, float((7 << cells).x))  # line 137


def fragment_modf_as_expression(v_color: vec3) -> vec4:
    return vec4(v_color, modf(v_color.x))  # line 141


def fragment_uvec_from_ivec_operands(v_color: vec3, *, cells: ivec2, mask: uvec2) -> vec4:
    return vec4(v_color, float((cells & mask).x))  # line 145


def fragment_assigns_sampler(v_color: vec3, *, tex: sampler2D) -> vec4:
    chosen = tex  # line 149
    return texture(chosen, v_color.xy)


def vertex_takes_derivative(in_pos: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), vec3(dFdx(in_pos.x))  # line 154


def fragment_offset_from_a_uniform(v_color: vec3, *, tex: sampler2D, shift: ivec2) -> vec4:
    return textureOffset(tex, v_color.xy, shift)  # line 158


def vertex_biased_offset_lookup(in_pos: vec3, *, tex: sampler2D) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), textureOffset(tex, in_pos.xy, ivec2(1, 1), 0.5).rgb  # line 162


def fragment_offset_on_a_cube(v_color: vec3, *, sky: samplerCube) -> vec4:
    return textureLodOffset(sky, v_color, 0.0, ivec2(1, 1))  # line 166


MISTAKES = {
    "vertex_returns_too_few": (15, "returns 2 values, but its annotation makes it return 3: gl_Position, v_color, v_uv"),
    "vertex_returns_too_many": (19, "returns 3 values, but its annotation makes it return 2: gl_Position, v_color"),
    "vertex_returns_wrong_type": (23, "returns float for v_color, which is vec3"),
    "fragment_misspelled_uniform": (27, "name 'brightnes' is not defined"),
    "fragment_unknown_function": (31, "name 'normalise' is not defined"),
    "fragment_returns_float": (35, "returns float: a fragment shader returns the colour, a vec4"),
    "fragment_changes_type": (40, "variable c is float; assigning vec3 would change its type"),
    "fragment_list": (45, "a list: use a vector"),
    "fragment_dict": (50, "a dict: use separate variables"),
    "fragment_comprehension": (55, "a comprehension: use a for loop"),
    "fragment_try": (60, "try: GLSL has no exceptions"),
    "fragment_with": (67, "with: GLSL has no context managers"),
    "fragment_lambda": (73, "lambda: define a helper function"),
    "fragment_generator": (78, "a generator: use a for loop"),
    "fragment_numpy_call": (83, "np.sin: a shader calls the dialect's built-ins"),
    "fragment_reads_list_global": (87, "history is a list: a shader reads only numbers, vectors and matrices"),
    "fragment_divides_ints": (91, "int / int: Python and GLSL disagree on it; write a // b"),
    "fragment_imports": (95, "import: a shader cannot import"),
    "fragment_float_condition": (100, "the condition v_color.x is float; GLSL needs a bool"),
    "fragment_no_return_at_end": (107, "must return a vec4 \\(or discard\\(\\)\\) at the end"),
    "fragment_wrong_builtin_arguments": (111, "dot\\(vec3, float\\): no such built-in; it takes dot\\(T, T\\)"),
    "fragment_array_index_outside": (120, "index 3 is outside float\\[3\\] \\(0 to 2\\)"),
    "fragment_array_of_wrong_length": (124, "array\\(float, 3\\)\\(...\\) takes 3 values, given 2"),
    "fragment_mixes_int_and_uint": (129, "int \\+ uint: int and uint do not mix in GLSL 3.30; convert one"),
    "fragment_divides_ivecs": (133, "ivec2 / int: Python and GLSL disagree on it; write a // b"),
    "fragment_shifts_scalar_by_vector": (137, "int << ivec2: shift a vector by a scalar or by a vector of its size"),
    "fragment_modf_as_expression": (141, "modf gives two values: write fraction, whole = modf\\(x\\)"),
    "fragment_uvec_from_ivec_operands": (145, "ivec2 & uvec2: int and uint do not mix"),
    "fragment_assigns_sampler": (149, "tex is a sampler2D: a sampler is a uniform, passed to the texture functions and "
                                      "helpers, never assigned"),
    "vertex_takes_derivative": (154, "dFdx\\(\\) is for fragment shaders"),
    "fragment_offset_from_a_uniform": (158, "textureOffset\\(\\): the offset must be a constant expression"),
    "vertex_biased_offset_lookup": (162, "textureOffset\\(\\) with a bias is for fragment shaders"),
    "fragment_offset_on_a_cube": (166, "textureLodOffset\\(samplerCube, vec3, float, ivec2\\): no such built-in"),
}
