"""Rasterization and the fragment stage, in one compiled loop per program (llvmpipe's split: setup per
triangle, coverage per pixel, then the fragment shader and the per-fragment operations):

  for each triangle: snap, signed area (drop zero area), face culling, re-order to positive area,
                     edge functions, bounding box, plane equations for z, 1/w and every varying
    for each pixel of the box: coverage by the edge functions (incremental along the row)
      depth test (before the shader: equivalent, since shaders cannot write depth), interpolation,
      fragment shader, discard, colour write (UNORM8), depth write.

The generic parts are the functions of rasterizer.py, culling.py, interpolation.py, depth_test.py and
output_merge.py; this module writes the loop that calls them around the program's fragment shader.
"""
from .vertex_stage import call_arguments, load_expression

LOOP = '''
@kernel
def run_fragment_stage(triangles, through_pipeline, window, varyings, modes, {uniform_arguments}color, depth, color_mask,
                       cull_mode, front_is_ccw, depth_test, depth_function, depth_write):
{uniform_loads}
    height, width = color.shape[0], color.shape[1]
    n_varyings = varyings.shape[1]
    a0 = np.empty(n_varyings, np.float32)
    dadx = np.empty(n_varyings, np.float32)
    dady = np.empty(n_varyings, np.float32)
    values = np.zeros(max(n_varyings, 1), np.float32)
    half = np.float32(0.5)
    one = np.float32(1.0)
    for t in range(triangles.shape[0]):
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        finite = True
        for i in (i0, i1, i2):
            for c in range(4):
                finite = finite and np.isfinite(window[i, c])
        if not finite:
            continue
        if cull_mode != 0 and through_pipeline[t] and draw_stage_culls(
                window[i0, 0], window[i0, 1], window[i1, 0], window[i1, 1], window[i2, 0], window[i2, 1],
                cull_mode, front_is_ccw):
            continue
        sx0, sy0 = snap(window[i0, 0]), snap(window[i0, 1])
        sx1, sy1 = snap(window[i1, 0]), snap(window[i1, 1])
        sx2, sy2 = snap(window[i2, 0]), snap(window[i2, 1])
        area = signed_area(sx0, sy0, sx1, sy1, sx2, sy2)
        if area == 0:
            continue
        gl_FrontFacing = is_front_facing(area, front_is_ccw)
        if is_culled(gl_FrontFacing, cull_mode):
            continue
        if area < 0:  # llvmpipe sets up (v1, v0, v2), keeping the last (provoking) vertex
            i0, i1 = i1, i0
            sx0, sy0, sx1, sy1 = sx1, sy1, sx0, sy0
        c0, dcdx0, dcdy0 = edge_setup(sx0, sy0, sx1, sy1)
        c1, dcdx1, dcdy1 = edge_setup(sx1, sy1, sx2, sy2)
        c2, dcdx2, dcdy2 = edge_setup(sx2, sy2, sx0, sy0)
        px_first, px_last = pixel_bounds(sx0, sx1, sx2, width)
        py_first, py_last = pixel_bounds(sy0, sy1, sy2, height)
        if px_first > px_last or py_first > py_last:
            continue
        x0, y0 = window[i0, 0], window[i0, 1]
        dx01, dy01, dx20, dy20 = setup_deltas(x0, y0, window[i1, 0], window[i1, 1], window[i2, 0], window[i2, 1])
        z_a0, z_dadx, z_dady = plane(window[i0, 2], window[i1, 2], window[i2, 2], x0, y0, dx01, dy01, dx20, dy20)
        w_a0, w_dadx, w_dady = plane(window[i0, 3], window[i1, 3], window[i2, 3], x0, y0, dx01, dy01, dx20, dy20)
        for k in range(n_varyings):
            if modes[k] == FLAT:
                a0[k], dadx[k], dady[k] = varyings[i2, k], 0, 0
            elif modes[k] == SMOOTH:
                a0[k], dadx[k], dady[k] = plane(varyings[i0, k] * window[i0, 3], varyings[i1, k] * window[i1, 3],
                                                varyings[i2, k] * window[i2, 3], x0, y0, dx01, dy01, dx20, dy20)
            else:
                a0[k], dadx[k], dady[k] = plane(varyings[i0, k], varyings[i1, k], varyings[i2, k],
                                                x0, y0, dx01, dy01, dx20, dy20)
        step0, step1, step2 = dcdx0 * 256, dcdx1 * 256, dcdx2 * 256
        for py in range(py_first, py_last + 1):
            e0 = c0 - step0 * px_first + dcdy0 * 256 * py
            e1 = c1 - step1 * px_first + dcdy1 * 256 * py
            e2 = c2 - step2 * px_first + dcdy2 * 256 * py
            fy = np.float32(py)
            for px in range(px_first, px_last + 1):
                if e0 > 0 and e1 > 0 and e2 > 0:
                    fx = np.float32(px)
                    z = evaluate(z_a0, z_dadx, z_dady, fx, fy)
                    z24 = to_z24(z)
                    if not depth_test or passes(depth_function, z24, depth[py, px]):
                        inverse_w = evaluate(w_a0, w_dadx, w_dady, fx, fy)
                        w = one / inverse_w
                        for k in range(n_varyings):
                            if modes[k] == FLAT:
                                values[k] = a0[k]
                            elif modes[k] == SMOOTH:
                                values[k] = evaluate(a0[k], dadx[k], dady[k], fx, fy) * w
                            else:
                                values[k] = evaluate(a0[k], dadx[k], dady[k], fx, fy)
{input_loads}
                        gl_FragCoord = vec4(fx + half, fy + half, z, inverse_w)
                        out_color, alive = fragment_shader({shader_arguments})
                        if alive:
                            for c in range(4):
                                if color_mask[c]:
                                    color[py, px, c] = to_unorm8(out_color[c])
                            if depth_test and depth_write:
                                depth[py, px] = z24
                e0 -= step0
                e1 -= step1
                e2 -= step2
'''


def generate_loop(program):
    shader = program.fragment
    offsets = program.varying_offsets
    loads = [f"    {v.name} = {load_expression(v, 'u_' + v.name, 0)}" for v in shader.uniforms]
    inputs = [f"                        {v.name} = load_{v.type}(values, {offsets[v.name]})"
              for v in shader.inputs if v.name in offsets]
    return LOOP.format(
        uniform_arguments="".join(f"u_{v.name}, " for v in shader.uniforms),
        uniform_loads="\n".join(loads) or "    pass",
        input_loads="\n".join(inputs) or "                        pass",
        shader_arguments=call_arguments(shader),
    )


def run(compiled, triangles, through_pipeline, window, varyings, uniforms, color, depth, state):
    program = compiled.program
    compiled.run_fragment_stage(
        triangles, through_pipeline, window, varyings, program.interpolation_modes,
        *[uniforms[v.name] for v in program.fragment.uniforms],
        color, depth, state.color_mask, state.cull_mode, state.front_is_ccw, state.depth_test,
        state.depth_function, state.depth_write)
