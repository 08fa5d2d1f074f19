"""The vertex stage's loop, one per program: the vertex shader over every (instance, vertex) slot of a
batch, reading attributes from flat float32/int32 arrays and writing clip positions (S, 4) and varyings
(S, K) as flat float32 arrays, with each vertex's outcode (geometry.clipping.outcode) and window coordinates
(geometry.viewport.window_of_shaded_vertex), as llvmpipe's draw JIT does. Generated source; its parameters
are declared in kernels.interface."""
from ..sampling.texture_state import VIEWS
from ..shading.types import SAMPLERS, array_parts, component_type, size_with_structs, vector_size
from .interface import check_template, user_name

LOOP = check_template('''
@kernel
def run_vertex_shader({parameters}):
    fp_state = flush_denormals()  # as llvmpipe draws (kernels/denormals.py)
{uniform_loads}
    width = {varying_width}
    outside = 0
    for s in range(n_slots):
        gl_InstanceID = np.int32(first_instance + s // n_per_instance)
        gl_VertexID = vertex_ids[s % n_per_instance]
{attribute_loads}
        {results} = vertex_shader({shader_arguments})
{varying_stores}
        store_vec4(out_positions, s * 4, p)
        code = outcode(p.x, p.y, p.z, p.w) & clip_planes  # no near and far planes under depth clamp
        out_codes[s] = code
        outside |= code
        window_of_shaded_vertex(out_window, s, p.x, p.y, p.z, p.w, scale, translate)
    restore_fp_state(fp_state)
    return outside != 0
''')


def load_expression(variable, array, index, structs=None):
    """Source that reads one shader input of the variable's type from a flat array (bools are int32; an array
    of N values is the tuple of their loads, one after another; a struct, built by the generated name
    `structs` gives its class, from its members' loads, ints as float32 bits)."""
    return _load(variable.type, array, index, {} if structs is None else structs, bits=variable.struct is not None)


def _load(type_name, array, index, structs, bits):
    sizes = {struct: cls.glsl_size for struct, (_, cls) in structs.items()}
    parts = array_parts(type_name)
    if parts is not None:
        element, length = parts
        width = size_with_structs(element, sizes)
        loads = [_load(element, array, f"{index} + {k * width}", structs, bits) for k in range(length)]
        return f"({', '.join(loads)},)"
    if type_name in structs:
        name, cls = structs[type_name]
        loads, offset = [], 0
        for _, member_type in cls.glsl_members:
            loads.append(_load(member_type, array, f"{index} + {offset}", structs, bits))
            offset += size_with_structs(member_type, sizes)
        return f"{name}({', '.join(loads)})"
    component = component_type(type_name)
    if component in ("int", "uint", "bool") and bits:         # a struct's int, uint and bool members: float32 bits
        words = [f"load_int_bits({array}, {index} + {k})" for k in range(vector_size(type_name))]
        if type_name in ("int", "bool", "uint"):
            return {"int": words[0], "bool": f"{words[0]} != 0", "uint": f"uint_wrap({words[0]})"}[type_name]
        return f"{type_name}({', '.join(words)})"
    return f"load_{type_name}({array}, {index})" if type_name != "bool" else f"{array}[{index}] != 0"


def struct_names(program):
    """struct name -> (its name in the generated module, its class), for the program's uniform structs."""
    return {cls.glsl_name: (user_name("struct", i), cls) for i, cls in enumerate(program.uniform_structs)}


def uniform_loads(program, shader, indent):
    """Each uniform's value, loaded once before the loop: user_uniform_value<i>."""
    structs = struct_names(program)
    loads = []
    for i, v in enumerate(shader.uniforms):
        value = f"{VIEWS[SAMPLERS[v.type].target].__name__}({user_name('texels', i)}, {user_name('texture', i)}, " \
                f"{user_name('texture_floats', i)})" \
            if v.type in SAMPLERS else load_expression(v, user_name('uniform', i), 0, structs)
        loads.append(f"{indent}{user_name('uniform_value', i)} = {value}")
    return "\n".join(loads) or f"{indent}pass"


def generate(program, interface):
    shader = program.vertex
    attribute_index = {v.name: i for i, v in enumerate(shader.attributes)}
    arguments, loads = [], []
    for v in shader.inputs:
        if v.name in attribute_index:
            i = attribute_index[v.name]
            divisor = user_name("divisor", i)
            loads += [f"        row = gl_VertexID if {divisor} == 0 else gl_InstanceID // {divisor}",
                      f"        {user_name('input', i)} = "
                      f"{load_expression(v, user_name('attribute', i), f'row * {v.size}')}"]
            arguments.append(user_name("input", i))
        else:
            arguments.append(v.name)  # gl_VertexID, gl_InstanceID: the loop's own variables
    arguments += [user_name("uniform_value", i) for i in range(len(shader.uniforms))]
    results = ["p"] + (["point_size"] if shader.writes_point_size else []) + \
        [user_name("varying", i) for i in range(len(program.varyings))]
    stores = ["        out_point_sizes[s] = point_size"] if shader.writes_point_size else []
    for i, (v, offset) in enumerate(zip(program.varyings, program.varying_offsets.values())):
        value = user_name("varying", i)
        if component_type(v.type) == "float":
            stores.append(f"        store_{v.type}(out_varyings, s * width + {offset}, {value})")
        else:                          # a flat int or uint varying: each component's bits in a float32 column
            components = [value] if v.size == 1 else [f"{value}.{c}" for c in "xyzw"[:v.size]]
            stores += [f"        store_int_bits(out_varyings, s * width + {offset + k}, {c})"
                       for k, c in enumerate(components)]
    return LOOP.format(parameters=interface.parameter_list, uniform_loads=uniform_loads(program, shader, "    "),
                       varying_width=program.varying_width, attribute_loads="\n".join(loads) or "        pass",
                       results=", ".join(results) if len(results) > 1 else "p",
                       shader_arguments=", ".join(arguments), varying_stores="\n".join(stores) or "        pass")
