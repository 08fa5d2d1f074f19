"""The vertex stage: one compiled loop per program runs the vertex shader over every (instance, vertex)
of a draw, reading attributes from float32/int32 arrays and writing clip positions (S, 4) and varyings
(S, K) as flat float32 arrays, with each vertex's outcode (clipping.outcode) and window coordinates
(viewport.window_of_shaded_vertex), as llvmpipe's draw JIT does. The loop is generated source (see
shader_compiler), one per program."""
import numpy as np


def load_expression(variable, array, index):
    """Source that reads one shader input of the variable's type from a flat array (bools are int32)."""
    return f"load_{variable.type}({array}, {index})" if variable.type != "bool" else f"{array}[{index}] != 0"


def call_arguments(shader):
    """Inputs, then uniforms, by position (the shader compiler makes the keyword-only uniforms positional)."""
    return ", ".join(v.name for v in shader.inputs + shader.uniforms)


def generate_loop(program):
    shader = program.vertex
    attributes = [v for v in shader.inputs if v.name not in ("gl_VertexID", "gl_InstanceID")]
    arguments = ["n_slots", "n_per_instance", "first_instance", "vertex_ids"]
    arguments += [f"a_{v.name}, d_{v.name}" for v in attributes]
    arguments += [f"u_{v.name}" for v in shader.uniforms]
    arguments += ["scale", "translate", "out_positions", "out_varyings", "out_window", "out_codes"]
    lines = ["@kernel", f"def run_vertex_shader({', '.join(arguments)}):"]
    lines += [f"    {v.name} = {load_expression(v, 'u_' + v.name, 0)}" for v in shader.uniforms]
    lines += [f"    width = {program.varying_width}",
              "    outside = 0",
              "    for s in range(n_slots):",
              "        gl_InstanceID = np.int32(first_instance + s // n_per_instance)",
              "        gl_VertexID = vertex_ids[s % n_per_instance]"]
    for v in attributes:  # d_<name>: 0 = per vertex, else the instance divisor
        lines += [f"        row = gl_VertexID if d_{v.name} == 0 else gl_InstanceID // d_{v.name}",
                  f"        {v.name} = {load_expression(v, 'a_' + v.name, f'row * {v.size}')}"]
    call = f"vertex_shader({call_arguments(shader)})"
    if not program.varyings:
        lines.append(f"        p = {call}")
    else:
        lines += [f"        result = {call}", "        p = result[0]"]
        for i, (v, offset) in enumerate(zip(program.varyings, program.varying_offsets.values())):
            lines.append(f"        store_{v.type}(out_varyings, s * width + {offset}, result[{i + 1}])")
    lines += ["        store_vec4(out_positions, s * 4, p)",
              "        code = outcode(p.x, p.y, p.z, p.w)",
              "        out_codes[s] = code",
              "        outside |= code",
              "        window_of_shaded_vertex(out_window, s, p.x, p.y, p.z, p.w, scale, translate)",
              "    return outside != 0"]
    return "\n".join(lines) + "\n"


def run(compiled, attributes, uniforms, batch, scale, translate):
    """Shade the batch's vertices (draw.Batch: int32 ids, for its instances). `attributes[name]` is
    (array, divisor) with the array already in the shader's component count and flattened; returns
    (positions (S, 4), varyings (S, K), window (S, 4), outcodes (S,), whether any vertex is outside a clip
    plane). The arguments and output arrays are made once per batch and program, and reused."""
    key = id(compiled)
    if batch.vertex_calls.get(key, (None,))[0] is not compiled:
        program = compiled.program
        n_per_instance = len(batch.vertex_ids)
        n_slots = n_per_instance * batch.instances
        outputs = (np.empty((n_slots, 4), np.float32), np.empty((n_slots, program.varying_width), np.float32),
                   np.empty((n_slots, 4), np.float32), np.empty(n_slots, np.int32))
        arguments = [n_slots, max(n_per_instance, 1), batch.first_instance, batch.vertex_ids]
        for variable in program.vertex.inputs:
            if variable.name not in ("gl_VertexID", "gl_InstanceID"):
                arguments += attributes[variable.name]
        arguments += [uniforms[v.name] for v in program.vertex.uniforms]
        batch.vertex_calls[key] = (compiled, arguments, outputs)
    _, arguments, (positions, varyings, window, codes) = batch.vertex_calls[key]
    outside = compiled.run_vertex_shader(*arguments, scale, translate, positions.reshape(-1), varyings.reshape(-1),
                                         window, codes)
    return positions, varyings, window, codes, outside
