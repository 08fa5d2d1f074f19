"""Rasterization and the fragment stage, in one compiled loop per program (llvmpipe's split: setup per
triangle, coverage per pixel, then the fragment shader and the per-fragment operations). Each thread owns
every n-th band of 16 rows and walks all triangles in order, so the result is the serial one:

  for each triangle touching the thread's rows: non-finite and draw-pipeline culls, snap, signed area
                     (drop zero area), face culling, re-order to positive area, edge functions, bounding box
    for each of its rows: the covered span, solved exactly from the integer edge functions
      (on the first covered row: plane equations for z, 1/w and every varying)
      over the span: z, Z24, 1/w and the varyings; then per fragment the depth test (before the shader:
        equivalent, since shaders cannot write depth), the fragment shader, discard, colour write
        (UNORM8) and depth write.

Into a 4x framebuffer (raster/multisample.py) the loop is written per sample where llvmpipe works per sample:
coverage, z, the depth test and the writes of each pixel's four samples (stored side by side in the arrays),
the shader still once per pixel; with GL_MULTISAMPLE off, 1x coverage written to all four samples.

The generic parts are the functions of raster/, geometry/culling.py and fragment/; this module writes the
loop that calls them around the program's fragment shader, with each varying component's interpolation
spelled out (the qualifiers are known when the program is made). Each covered row span is interpolated
first, as float32 arrays in a loop LLVM vectorizes, then walked fragment by fragment. Its parameters are
declared in kernels.interface.

Stage timing is a variant of the loop, chosen when it is generated (`STAGES`): the variant for a stage
stops after it (setup: plane equations only; raster: coverage, interpolation and, for fragment-by-fragment
shading, the depth test; fragment: the shader, without writes). The drawing variant has no such code.
Pixel history is a variant too (`HISTORY`): it shades fragment by fragment (or in quads), runs the shader for
fragments of watched pixels that fail the depth test as well, and records each one (kernels/history.py).
"""
from ..shading.qualifiers import FLAT, NOPERSPECTIVE, SMOOTH
from ..shading.types import component_type
from ..api.constants import LINES, POINTS, TRIANGLES
from ..fragment.render_targets import RGBA8
from ..raster.multisample import (BOTTOM_LEAK, LEFT_LEAK, PER_SAMPLE, PIXEL_ON_SAMPLES, SAMPLE_OFFSETS,
                                  SAMPLE_POSITIONS, SAMPLES, SINGLE)
from .history import DEPTH_FAILED, DEPTH_OFF, DEPTH_PASSED, record_statements
from .interface import check_template, component_name, user_name
from .vertex_loop import uniform_loads

STAGES = ("setup", "raster", "fragment", "output")   # the timed stages of this loop; "output" draws
DRAW = "output"
HISTORY = "history"   # draws, and records the fragments reaching the watched pixels (kernels/history.py)
VARIANTS = STAGES + (HISTORY,)

LOOP = check_template('''
@parallel_kernel
def run_fragment_stage({parameters}):
    for part in prange(n_threads):  # each thread owns every n_threads-th band of rows, and sees every triangle
        run_fragment_part(part, {parameters})


@kernel
def run_fragment_part(part_index, {parameters}):
    """One thread's share of run_fragment_stage (a function of its own: Numba's parallel compilation
    then has only the small loop above to transform)."""
    fp_state = flush_denormals()  # as llvmpipe's rasterizer threads run (kernels/denormals.py)
{uniform_loads}
    height, width = target_height, target_width
    half = np.float32(0.5)
    one = np.float32(1.0)
    zero = np.float32(0.0)
    pixel_centre = {pixel_centre}  # where pixel (0, 0) is in the planes: its centre, or its corner with multisampling
    rgba8_blend = program_of(blend_state, RGBA8_PROGRAM)  # RGBA8 blending's program, as values (fragment/blending.py)
    for part in range(part_index, part_index + 1):
        span_z = np.empty(width, np.float32)
        span_z24 = np.empty(width, np.uint32)
        span_inverse_w = np.empty(width, np.float32)
        span_color = np.empty(width, np.uint32)
        span_alive = np.empty(width, np.bool_)
{span_arrays}
        for t in range(triangles.shape[0]):
{primitive_setup}
            planes_ready = False
            z_a0 = z_dadx = z_dady = w_a0 = w_dadx = w_dady = z_offset = zero
{plane_defaults}
            for band in range(py_first >> BAND_BITS, (py_last >> BAND_BITS) + 1):
                if band % n_threads != part{setup_only_skip}:
                    continue
{rows}
    restore_fp_state(fp_state)
''')


# Triangle setup: culls, snapping, the fill rule's edge functions, the pixel bounds (lp_setup_tri.c).
TRIANGLE_SETUP = check_template('''
            i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            nonfinite = zero  # x - x is 0 for a finite x, NaN for an infinite or NaN one
            for i in (i0, i1, i2):
                for c in range(4):
                    nonfinite += window[i, c] - window[i, c]
            if nonfinite != zero:
                continue
            sy0, sy1, sy2 = {snap}(window[i0, 1]), {snap}(window[i1, 1]), {snap}(window[i2, 1])
            # the scissor box bounds the pixels, as llvmpipe's scissor planes bound coverage (lp_setup_tri.c):
            # a quad's lanes outside it are helpers
            py_first, py_last = {pixel_bounds}(sy0, sy1, sy2, height)
            py_first, py_last = {scissored}(py_first, py_last, scissor[1], scissor[3])
            if not owns_rows(part, n_threads, py_first, py_last):
                continue
            if cull_mode != 0 and through_pipeline[t] and draw_stage_culls(
                    window[i0, 0], window[i0, 1], window[i1, 0], window[i1, 1], window[i2, 0], window[i2, 1],
                    cull_mode, front_is_ccw):
                continue
            sx0, sx1, sx2 = {snap}(window[i0, 0]), {snap}(window[i1, 0]), {snap}(window[i2, 0])
            area = signed_area(sx0, sy0, sx1, sy1, sx2, sy2)
            if area == 0:
                continue
            front_facing = is_front_facing(area, front_is_ccw)
            if is_culled(front_facing, cull_mode):
                continue
            if area < 0:  # llvmpipe sets up (v1, v0, v2), or (v0, v2, v1) under the first-vertex convention,
                if first_provoking:  # keeping the provoking vertex in place (lp_setup_tri.c triangle_both)
                    i1, i2 = i2, i1
                    sx1, sy1, sx2, sy2 = sx2, sy2, sx1, sy1
                else:
                    i0, i1 = i1, i0
                    sx0, sy0, sx1, sy1 = sx1, sy1, sx0, sy0
            provoking = i0 if first_provoking else i2
            c0, dcdx0, dcdy0 = edge_setup(sx0, sy0, sx1, sy1)
            c1, dcdx1, dcdy1 = edge_setup(sx1, sy1, sx2, sy2)
            c2, dcdx2, dcdy2 = edge_setup(sx2, sy2, sx0, sy0)
            px_first, px_last = {pixel_bounds}(sx0, sx1, sx2, width)
            px_first, px_last = {scissored}(px_first, px_last, scissor[0], scissor[2])
            if px_first > px_last:
                continue
''')


# Point setup: the covered square (raster/points.py, lp_setup_point.c); a point is always front facing.
POINT_SETUP = check_template('''
            i0 = i1 = i2 = provoking = triangles[t, 0]
            point_x, point_y = window[i0, 0], window[i0, 1]
            if point_x - point_x != zero or point_y - point_y != zero:  # not finite: nothing is drawn
                continue
            point_width = fixed_width(point_sizes[i0] if per_vertex_point_size else point_size)
            px_first, px_last, py_first, py_last = point_square(point_x, point_y, point_width, scissor)
            if px_first > px_last or not owns_rows(part, n_threads, py_first, py_last):
                continue
            front_facing = True
''')


# Line setup: the quad of raster/lines.py (lp_setup_line.c), its four edges with the triangles' fill rule; a
# line's flat varyings are its first or second vertex's, and it is always front facing.
LINE_SETUP = check_template('''
            i0, i1 = triangles[t, 0], triangles[t, 1]
            i2 = i1
            nonfinite = zero
            for c in range(4):
                nonfinite += (window[i0, c] - window[i0, c]) + (window[i1, c] - window[i1, c])
            if nonfinite != zero:
                continue
            provoking = i0 if first_provoking else i1
            (drawn, qx0, qx1, qx2, qx3, qy0, qy1, qy2, qy3, info_dx, info_dy,
             ooa) = line_setup(window[i0, 0], window[i0, 1], window[i1, 0], window[i1, 1], line_width)
            if not drawn:
                continue
            py_first, py_last = quad_bounds(qy0, qy1, qy2, qy3, scissor[1], scissor[3] - 1)
            if not owns_rows(part, n_threads, py_first, py_last):
                continue
            px_first, px_last = quad_bounds(qx0, qx1, qx2, qx3, scissor[0], scissor[2] - 1)
            if px_first > px_last:
                continue
            c0, dcdx0, dcdy0 = edge_setup(qx0, qy0, qx1, qy1)
            c1, dcdx1, dcdy1 = edge_setup(qx1, qy1, qx2, qy2)
            c2, dcdx2, dcdy2 = edge_setup(qx2, qy2, qx3, qy3)
            c3, dcdx3, dcdy3 = edge_setup(qx3, qy3, qx0, qy0)
            front_facing = line_facing[t]  # a wireframe triangle's face; other lines are front facing
''')


# The plane equations of z, 1/w and the varyings, once per triangle, when it is found to cover a pixel.
PLANES = check_template('''
                    if not planes_ready:  # plane equations only for triangles that cover a pixel
                        planes_ready = True
                        x0, y0 = window[i0, 0], window[i0, 1]
                        dx01, dy01, dx20, dy20 = setup_deltas(x0, y0, window[i1, 0], window[i1, 1],
                                                              window[i2, 0], window[i2, 1])
                        z_a0, z_dadx, z_dady = plane(window[i0, 2], window[i1, 2], window[i2, 2],
                                                     x0, y0, dx01, dy01, dx20, dy20, pixel_centre)
                        if polygon_offset:  # one per triangle, added to every pixel's z
                            z_offset = depth_offset(x0, y0, window[i0, 2], window[i1, 0], window[i1, 1],
                                                    window[i1, 2], window[i2, 0], window[i2, 1], window[i2, 2],
                                                    offset_units, offset_factor)
                        w_a0, w_dadx, w_dady = plane(window[i0, 3], window[i1, 3], window[i2, 3],
                                                     x0, y0, dx01, dy01, dx20, dy20, pixel_centre)
{plane_setup}
{stop_after_setup}
''')


# A point's planes: constant ones of the vertex's values (a smooth varying's times w0, divided by it again per
# pixel), and gl_PointCoord's across the square (lp_setup_point.c setup_point_coefficients).
POINT_PLANES = check_template('''
                    if not planes_ready:
                        planes_ready = True
                        w0 = window[i0, 3]
                        z_a0, w_a0 = window[i0, 2], w0
{plane_setup}
{stop_after_setup}
''')


# A line's planes, along its major axis (raster/lines.py line_plane); z adds the offset slot, which line setup
# leaves 0 (lp_bld_interp.c), so z_offset stays zero.
LINE_PLANES = check_template('''
                    if not planes_ready:
                        planes_ready = True
                        x0, y0 = window[i0, 0], window[i0, 1]
                        z_a0, z_dadx, z_dady = line_plane(window[i0, 2], window[i1, 2], x0, y0, info_dx, info_dy, ooa)
                        w_a0, w_dadx, w_dady = line_plane(window[i0, 3], window[i1, 3], x0, y0, info_dx, info_dy, ooa)
{plane_setup}
{stop_after_setup}
''')


# The fragment stage row by row: each covered span's depth and varyings as arrays, then the shader.
ROWS = check_template('''
                for py in range(max(py_first, band << BAND_BITS), min(py_last, ((band + 1) << BAND_BITS) - 1) + 1):
{row_coverage}
                    if first > last{setup_only_empty}:
                        continue
{planes}
                    fy = np.float32(py)
                    at_y = fy{plus_centre}  # where the planes are evaluated: the pixel's centre in their frame
                    for i in range(last - first + 1):  # the span's depth and varyings, as arrays (SIMD)
                        fx = np.float32(first + i)
                        at_x = fx{plus_centre}
                        z = evaluate(z_a0, z_dadx, z_dady, at_x, at_y)
                        if polygon_offset:
                            z = z + z_offset
                        span_z[i] = z
                        span_z24[i] = to_z24(z, depth_low, depth_high)
                        inverse_w = evaluate(w_a0, w_dadx, w_dady, at_x, at_y)
                        span_inverse_w[i] = inverse_w
                        w = one / inverse_w
{interpolate}
{shading}
''')


# The fragment stage quad by quad, for a shader that reads the other pixels of its 2x2 quad (derivatives,
# texture(); compiler/quads.py): quads at even x and y, as llvmpipe's (lp_bld_quad.c), every lane shaded,
# those outside the triangle (helpers) from their extrapolated plane values; a lane is written where it is
# covered, passes the depth test and is alive. A quad no lane of which is kept is not shaded.
QUAD_ROWS = check_template('''
                band_last = min(py_last, ((band + 1) << BAND_BITS) - 1)
                for py in range(max(py_first, band << BAND_BITS) & ~1, band_last + 1, 2):
{empty_rows}
                    if py >= py_first:
{row_coverage}
                    if py + 1 <= band_last:
{next_row_coverage}
                    if first0 > last0 and first1 > last1{setup_only_empty}:
                        continue
{planes}
                    low = min(first0 if first0 <= last0 else width, first1 if first1 <= last1 else width)
                    high = max(last0 if first0 <= last0 else -1, last1 if first1 <= last1 else -1)
                    for qx in range(low & ~1, high + 1, 2):
{lanes}
                        if not ({lane_kept}0 or {lane_kept}1 or {lane_kept}2 or {lane_kept}3):
                            continue
{stop_after_raster}
                        {results} = fragment_shader({shader_arguments})
{record}
{stop_after_fragment}
{writes}
''')


# One fragment's inputs and the shader's call, in both ways of shading.
CALL_SHADER = check_template('''
                        fx = np.float32(px)
                        z = span_z[i]
                        inverse_w = span_inverse_w[i]
{varying_loads}
{input_loads}
                        out_color, alive = fragment_shader({shader_arguments})
''')


# Straight-line shaders run over the whole span, where LLVM vectorizes them, and the depth test follows;
# others run fragment by fragment after the depth test, so that rejected fragments cost nothing.
SHADE_SPAN = check_template('''
{stop_after_raster}
                    for i in range(last - first + 1):  # the fragment shader over the span
                        px = first + i
{call_shader}
                        span_color[i] = pack_unorm8(out_color)
                        span_alive[i] = alive
{stop_after_fragment}
                    # depth test and output merge, branch free (SIMD): a loop for each case, so that none tests it;
                    # indexed in place (a slice of a row costs its reference counting, per row)
                    if depth_test:
                        if blending:
                            for i in range(last - first + 1):
                                stored = depth[py, first + i]
                                keep = span_alive[i] & passes(depth_function, span_z24[i], stored)
                                old = color0[py, first + i]
                                color0[py, first + i] = merge(old, run_program(old, span_color[i], rgba8_blend),
                                                              color_masks[0]) if keep else old
                                depth[py, first + i] = span_z24[i] if keep & depth_write else stored
                        else:
                            for i in range(last - first + 1):
                                stored = depth[py, first + i]
                                keep = span_alive[i] & passes(depth_function, span_z24[i], stored)
                                old = color0[py, first + i]
                                color0[py, first + i] = merge(old, span_color[i], color_masks[0]) if keep else old
                                depth[py, first + i] = span_z24[i] if keep & depth_write else stored
                    elif blending:
                        for i in range(last - first + 1):
                            old = color0[py, first + i]
                            color0[py, first + i] = merge(old, run_program(old, span_color[i], rgba8_blend),
                                                          color_masks[0]) if span_alive[i] else old
                    else:
                        for i in range(last - first + 1):
                            old = color0[py, first + i]
                            color0[py, first + i] = merge(old, span_color[i], color_masks[0]) if span_alive[i] else old
''')
SHADE_FRAGMENTS = check_template('''
                    for i in range(last - first + 1):  # each fragment: depth test, shader, output merge
                        px = first + i
{coverage}
{stop_after_raster}
{call_shader}
{record}
                        if not alive:
                            continue
{stop_after_fragment}
{writes}
''')


def _interpolated(program, primitive):
    """Each interpolated component's mode: the varyings', then for a point draw whose shader reads
    gl_PointCoord its s and t (perspective, with planes of their own)."""
    modes = list(program.interpolation_modes)
    return modes + [SMOOTH, SMOOTH] if primitive == POINTS and _reads_point_coord(program) else modes


def _reads_point_coord(program):
    return any(v.name == "gl_PointCoord" for v in program.fragment.inputs)


def _plane_code(program, primitive):
    """Source for each interpolated component k (_interpolated): its default, its plane setup (a triangle's,
    a point's or a line's), its span array and values."""
    code = {"defaults": [], "setup": [], "span_arrays": [], "interpolate": [], "varying_loads": []}
    modes = _interpolated(program, primitive)
    n_varyings = len(program.interpolation_modes)
    for k, mode in enumerate(modes):
        a0, dadx, dady = component_name("a0", k), component_name("dadx", k), component_name("dady", k)
        span, value = component_name("span", k), component_name("value", k)
        if mode == FLAT:
            code["defaults"].append(f"            {a0} = zero")
            code["setup"].append(f"                        {a0} = varyings[provoking, {k}]")
            code["varying_loads"].append(f"                        {value} = {a0}")
            continue
        code["defaults"].append(f"            {a0} = {dadx} = {dady} = zero")
        if k == n_varyings:            # gl_PointCoord's s and t, set up together
            t_a0, t_dadx, t_dady = (component_name(kind, k + 1) for kind in ("a0", "dadx", "dady"))
            code["setup"].append(f"                        {a0}, {dadx}, {dady}, {t_a0}, {t_dadx}, {t_dady} = "
                                 "point_coord_planes(point_x, point_y, point_width, w0)")
        elif k > n_varyings:           # gl_PointCoord's t: set up with s
            pass
        elif primitive == POINTS:  # constant planes: the vertex's value (times w0 when divided by it)
            code["setup"].append(f"                        {a0} = varyings[i0, {k}]" +
                                 (" * w0" if mode == SMOOTH else ""))
        elif primitive == LINES:
            weight = " * window[{i}, 3]" if mode == SMOOTH else ""
            ends = ", ".join(f"varyings[{i}, {k}]" + weight.format(i=i) for i in ("i0", "i1"))
            code["setup"].append(f"                        {a0}, {dadx}, {dady} = line_plane({ends}, x0, y0, info_dx, "
                                 "info_dy, ooa)")
        else:
            weight = " * window[{i}, 3]" if mode == SMOOTH else ""
            corners = ", ".join(f"varyings[{i}, {k}]" + weight.format(i=i) for i in ("i0", "i1", "i2"))
            code["setup"].append(f"                        {a0}, {dadx}, {dady} = plane({corners}, x0, y0, dx01, "
                                 "dy01, dx20, dy20, pixel_centre)")
        code["span_arrays"].append(f"        {span} = np.empty(width, np.float32)")
        code["interpolate"].append(f"                        {span}[i] = evaluate({a0}, {dadx}, {dady}, at_x, at_y)"
                                   + (" * w" if mode == SMOOTH else ""))
        code["varying_loads"].append(f"                        {value} = {span}[i]")
    return code


def _stop(variant, stage, statement, indent):
    """The statement that ends the timing variant for `stage` there; nothing in the others."""
    return f"{' ' * indent}{statement}  # timing variant: stop after {stage}" if variant == stage else ""


def _input_loads(program, indent, primitive, lane=None):
    """The fragment shader's inputs, loaded from the interpolated values, and the names it is called with:
    those of the row-by-row loop, or of quad lane `lane` (0-3)."""
    offsets = program.varying_offsets
    pad = " " * indent
    suffix = "" if lane is None else f"lane{lane}_"
    fx, fy, z, inverse_w = ("fx", "fy", "z", "inverse_w") if lane is None else \
        (f"lane{lane}_x", f"lane{lane}_y", f"lane{lane}_z", f"lane{lane}_inverse_w")
    value_kind = "value" if lane is None else f"value{lane}"
    loads, arguments = [], []
    for i, v in enumerate(program.fragment.inputs):
        name = user_name(f"{suffix}input", i)
        if v.name == "gl_FragCoord":
            loads.append(f"{pad}{name} = vec4({fx} + half, {fy} + half, {z}, {inverse_w})")
        elif v.name == "gl_PointCoord":  # its two components after the varyings' (a point draw's); else unused
            s_t = [component_name(value_kind, len(program.interpolation_modes) + c) for c in range(2)]
            loads.append(f"{pad}{name} = vec2({s_t[0]}, {s_t[1]})" if primitive == POINTS else
                         f"{pad}{name} = vec2(zero, zero)")
        elif v.name == "gl_FrontFacing":
            name = "front_facing"
        else:
            components = [component_name(value_kind, offsets[v.name] + c) for c in range(v.size)]
            if component_type(v.type) != "float":                  # a flat int or uint comes as its bits, copied
                components = [f"floatBitsToInt({c})" for c in components]
            value = components[0] if v.type in ("float", "int") else f"uint_wrap({components[0]})" \
                if v.type == "uint" else f"{v.type}({', '.join(components)})"
            loads.append(f"{pad}{name} = {value}")
        arguments.append(name)
    return loads, arguments


def _quad_lanes(program, primitive, multisampling, history):
    """Each lane's position, depth, 1/w, varyings and inputs, and whether it is kept (covered and through the
    depth test; with multisampling, keep<lane>_samples says which samples); the shader's arguments, all lanes'
    inputs then the uniforms. The history variant also says whether each lane is covered (covered<lane>; with
    multisampling, covered<lane>_samples)."""
    pad = " " * 24
    lines, arguments = [], []
    for lane in range(4):
        dx, dy = lane & 1, lane >> 1
        x, y, name = f"qx + {dx}" if dx else "qx", f"py + {dy}" if dy else "py", f"lane{lane}"
        at_x, at_y = f"{name}_x{_plus_centre(multisampling)}", f"{name}_y{_plus_centre(multisampling)}"
        lines += [f"{pad}{name}_x, {name}_y = np.float32({x}), np.float32({y})",
                  f"{pad}{name}_z = evaluate(z_a0, z_dadx, z_dady, {at_x}, {at_y})",
                  f"{pad}if polygon_offset:",
                  f"{pad}    {name}_z = {name}_z + z_offset",
                  f"{pad}{name}_z24 = to_z24({name}_z, depth_low, depth_high)",
                  f"{pad}{name}_inverse_w = evaluate(w_a0, w_dadx, w_dady, {at_x}, {at_y})",
                  f"{pad}{name}_w = one / {name}_inverse_w"]
        if multisampling == PER_SAMPLE:
            if history:
                lines += _sample_coverage(24, x, y, f"{name}_x", f"{name}_y", dy, f"covered{lane}_samples", False)
                lines.append(f"{pad}covered{lane} = covered{lane}_samples != 0")
            lines += _sample_coverage(24, x, y, f"{name}_x", f"{name}_y", dy, f"keep{lane}_samples")
            lines.append(f"{pad}keep{lane} = keep{lane}_samples != 0")
        elif history:
            lines += [f"{pad}covered{lane} = first{dy} <= {x} <= last{dy}",
                      f"{pad}keep{lane} = covered{lane} and (not depth_test or passes("
                      f"depth_function, {name}_z24, depth[{y}, {_pixel_depth(multisampling, x)}]))"]
        else:
            lines.append(f"{pad}keep{lane} = first{dy} <= {x} <= last{dy} and (not depth_test or passes("
                         f"depth_function, {name}_z24, depth[{y}, {_pixel_depth(multisampling, x)}]))")
        for k, mode in enumerate(_interpolated(program, primitive)):
            a0, dadx, dady = component_name("a0", k), component_name("dadx", k), component_name("dady", k)
            value = component_name(f"value{lane}", k)
            if mode == FLAT:
                lines.append(f"{pad}{value} = {a0}")
            else:
                weight = f" * {name}_w" if mode == SMOOTH else ""
                lines.append(f"{pad}{value} = evaluate({a0}, {dadx}, {dady}, {at_x}, {at_y}){weight}")
        loads, lane_arguments = _input_loads(program, 24, primitive, lane)
        lines += loads
        arguments += lane_arguments
    arguments += [user_name("uniform_value", i) for i in range(len(program.fragment.uniforms))]
    return lines, arguments


def _colour_writes(program, layout, y, x, result, indent):
    """The statements writing the shader's outputs (`result`: its one output, or the tuple of them) at (y, x):
    output i into attachment i, by its format (fragment/render_targets.py); an output beyond the attachments
    is dropped, as llvmpipe drops it."""
    several = len(program.fragment.colours) > 1
    return [" " * indent + target.write_source(f"color{i}", y, x, f"{result}[{i}]" if several else result,
                                               f"color_masks[{i}]")
            for i, target in enumerate(layout[:len(program.fragment.colours)])]


def _quad_writes(program, layout, multisampling):
    pad = " " * 24
    lines = []
    for lane in range(4):
        x, y = ("qx + 1" if lane & 1 else "qx"), ("py + 1" if lane >> 1 else "py")
        lines += [f"{pad}if keep{lane} and lane{lane}_alive:",
                  *_writes(program, layout, multisampling, y, x, f"lane{lane}_colour", f"lane{lane}_z24",
                           f"keep{lane}_samples", 28)]
    return lines


def _plus_centre(multisampling):
    """What turns a pixel's index into where its centre is in the planes' frame (_plane_code)."""
    return " + half" if multisampling == PER_SAMPLE else ""


def _pixel_depth(multisampling, x):
    """The column of pixel x's depth: its own, or on a 4x target without GL_MULTISAMPLE its sample 0's."""
    return x if multisampling == SINGLE else f"{SAMPLES} * ({x})"


def _row_coverage(multisampling, span, y, row, indent):
    """Statements setting first<row>, last<row>: the pixels of row y with a covered sample; with multisampling
    per sample also each sample's span (first<row>_sample<s>, last<row>_sample<s>)."""
    pad = " " * indent
    if multisampling != PER_SAMPLE:
        return [f"{pad}first{row}, last{row} = {span.format(y=y)}"]
    lines = [f"{pad}first{row}_sample{s}, last{row}_sample{s} = sample_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, "
             f"dcdx2, dcdy2, {y}, {sx}, {sy}, px_first, px_last)" for s, (sx, sy) in enumerate(SAMPLE_POSITIONS)]
    spans = ", ".join(f"first{row}_sample{s}, last{row}_sample{s}" for s in range(SAMPLES))
    return lines + [f"{pad}first{row}, last{row} = covered_pixels({spans})"]


def _empty_rows(multisampling):
    """A quad's rows before they are found to be in the triangle: no pixel (nor sample) covered."""
    names = [f"first{row}, last{row}" for row in (0, 1)]
    if multisampling == PER_SAMPLE:
        names += [f"first{row}_sample{s}, last{row}_sample{s}" for row in (0, 1) for s in range(SAMPLES)]
    return [f"                    {name} = 1, 0" for name in names]


def _sample_coverage(indent, x, y, fx, fy, row, kept, depth_tested=True):
    """With multisampling per sample: statements setting `kept` to the mask of pixel (x, y)'s samples covered,
    inside the scissor as llvmpipe's planes let them (LEFT_LEAK, BOTTOM_LEAK) and (`depth_tested`) through the
    depth test, and <kept>_z24_<s> to each sample's Z24: z evaluated at the sample (notes/llvmpipe-msaa.md
    section 4)."""
    pad = " " * indent
    lines = [f"{pad}{kept} = " + " | ".join(f"in_span({x}, first{row}_sample{s}, last{row}_sample{s}, {1 << s})"
                                            for s in range(SAMPLES)),
             f"{pad}if {x} == scissor[0] - 1:",
             f"{pad}    {kept} &= {LEFT_LEAK}",
             f"{pad}if {y} == scissor[1] - 1:",
             f"{pad}    {kept} &= {BOTTOM_LEAK}"]
    for s, (offset_x, offset_y) in enumerate(SAMPLE_OFFSETS):
        z, z24 = f"{kept}_z_{s}", f"{kept}_z24_{s}"
        lines += [f"{pad}{z} = evaluate(z_a0, z_dadx, z_dady, {fx} + np.float32({float(offset_x)!r}), "
                  f"{fy} + np.float32({float(offset_y)!r}))",
                  f"{pad}if polygon_offset:",
                  f"{pad}    {z} = {z} + z_offset",
                  f"{pad}{z24} = to_z24({z}, depth_low, depth_high)"]
        if depth_tested:
            lines += [f"{pad}if depth_test and {kept} & {1 << s} and not passes(depth_function, {z24}, "
                      f"depth[{y}, {SAMPLES} * ({x}) + {s}]):",
                      f"{pad}    {kept} &= {~(1 << s) & 0xF}"]
    return lines


def _fragment_coverage(multisampling, history):
    """The row-by-row loop's test of fragment i (pixel px): covered, and through the depth test, or `continue`.
    The history variant goes on with a fragment that fails the depth test at a watched pixel, to record it, and
    sets depth_passed (with multisampling, covered_samples too)."""
    pad = " " * 24
    if multisampling == PER_SAMPLE:
        lines = [f"{pad}fx = np.float32(px)"]
        if history:
            lines += [*_sample_coverage(24, "px", "py", "fx", "fy", "", "covered_samples", False),
                      f"{pad}if covered_samples == 0:", f"{pad}    continue"]
        lines += _sample_coverage(24, "px", "py", "fx", "fy", "", "kept_samples")
        if not history:
            return lines + [f"{pad}if kept_samples == 0:", f"{pad}    continue"]
        return lines + [f"{pad}depth_passed = kept_samples != 0",
                        f"{pad}if not depth_passed and watched_pixel(history_index, px, py) < 0:", f"{pad}    continue"]
    passes_test = f"passes(depth_function, z24, depth[py, {_pixel_depth(multisampling, 'px')}])"
    if not history:
        return [f"{pad}z24 = span_z24[i]", f"{pad}if depth_test and not {passes_test}:", f"{pad}    continue"]
    return [f"{pad}z24 = span_z24[i]", f"{pad}depth_passed = not depth_test or {passes_test}",
            f"{pad}if not depth_passed and watched_pixel(history_index, px, py) < 0:", f"{pad}    continue"]


def _record(program, multisampling, x, y, outputs, lane=None):
    """The history variant's statements recording the fragment of pixel (x, y) (kernels/history.py) when it is
    watched: the row-by-row loop's (lane None, then going on only if it passed the depth test) or quad lane
    `lane`'s, if covered."""
    depth_status = (f"({DEPTH_OFF} if not depth_test else {DEPTH_PASSED} if {{passed}} else {DEPTH_FAILED})")
    n_components = len(program.interpolation_modes)
    if lane is None:
        passed, indent, covered_samples, kept_samples = "depth_passed", 24, "covered_samples", "kept_samples"
        z, z24, alive, value_kind = "z", "span_z24[i]", "alive", "value"
    else:
        passed, indent, covered_samples, kept_samples = f"keep{lane}", 28, f"covered{lane}_samples", f"keep{lane}_samples"
        z, z24, alive, value_kind = f"lane{lane}_z", f"lane{lane}_z24", f"lane{lane}_alive", f"value{lane}"
    if multisampling == PER_SAMPLE:
        covered, kept = covered_samples, kept_samples
    elif multisampling == PIXEL_ON_SAMPLES:
        covered, kept = str((1 << SAMPLES) - 1), f"({(1 << SAMPLES) - 1} if {passed} else 0)"
    else:
        covered, kept = "1", f"(1 if {passed} else 0)"
    lines = record_statements(indent, x, y, outputs, len(program.fragment.colours),
                              [component_name(value_kind, k) for k in range(n_components)], z=z, z24=z24,
                              depth_status=depth_status.format(passed=passed), alive=alive, covered=covered,
                              passed=kept)
    if lane is None:
        return lines + [f"{' ' * indent}if not depth_passed:", f"{' ' * indent}    continue"]
    return [f"{' ' * 24}if covered{lane}:", *lines]


def _writes(program, layout, multisampling, y, x, result, z24, kept, indent):
    """The statements writing a kept fragment of pixel (x, y): its colour outputs and its depth; on a 4x target
    into every sample kept (per sample), or every sample, with the depth in sample 0 (GL_MULTISAMPLE off)."""
    pad = " " * indent
    if multisampling == SINGLE:
        return [*_colour_writes(program, layout, y, x, result, indent),
                f"{pad}if depth_test and depth_write:", f"{pad}    depth[{y}, {x}] = {z24}"]
    if multisampling == PIXEL_ON_SAMPLES:
        lines = [line for s in range(SAMPLES)
                 for line in _colour_writes(program, layout, y, f"{SAMPLES} * ({x}) + {s}", result, indent)]
        return lines + [f"{pad}if depth_test and depth_write:", f"{pad}    depth[{y}, {SAMPLES} * ({x})] = {z24}"]
    lines = []
    for s in range(SAMPLES):
        column = f"{SAMPLES} * ({x}) + {s}"
        lines += [f"{pad}if {kept} & {1 << s}:",
                  *_colour_writes(program, layout, y, column, result, indent + 4),
                  f"{pad}    if depth_test and depth_write:",
                  f"{pad}        depth[{y}, {column}] = {kept}_z24_{s}"]
    return lines


def generate(program, interface, variant=DRAW, quads=False, layout=(RGBA8,), primitive=TRIANGLES,
             multisampling=SINGLE):
    """The loop's source; `variant` is DRAW, or the stage (STAGES) after which a timing variant stops; `quads`:
    the shader is in lockstep over 2x2 quads (compiler/quads.py); `layout`: the colour attachments' formats
    (render_targets.RenderTarget each); `primitive`: TRIANGLES, POINTS (rows (v, v, v)) or LINES (rows
    (v0, v1, v1)); `multisampling`: raster.multisample's SINGLE, PER_SAMPLE (triangles only) or
    PIXEL_ON_SAMPLES."""
    assert variant in VARIANTS, variant
    history = variant == HISTORY
    assert multisampling != PER_SAMPLE or primitive == TRIANGLES, "multisampled points and lines"
    shader = program.fragment
    code = _plane_code(program, primitive)
    setup_only = variant == "setup"
    setup, plane_template, span = {
        TRIANGLES: (TRIANGLE_SETUP, PLANES, "row_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, {y}, "
                                            "px_first, px_last)"),
        POINTS: (POINT_SETUP, POINT_PLANES, "px_first, px_last"),
        LINES: (LINE_SETUP, LINE_PLANES, "quad_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, c3, "
                                         "dcdx3, dcdy3, {y}, px_first, px_last)")}[primitive]
    planes = plane_template.format(plane_setup="\n".join(code["setup"]) or "                        pass",
                                   stop_after_setup=_stop(variant, "setup", "break", 20)).strip("\n")
    if quads:
        lanes, arguments = _quad_lanes(program, primitive, multisampling, history)
        rows = QUAD_ROWS.format(
            planes=planes, lanes="\n".join(lanes), shader_arguments=", ".join(arguments),
            empty_rows="\n".join(_empty_rows(multisampling)),
            row_coverage="\n".join(_row_coverage(multisampling, span, "py", 0, 24)),
            next_row_coverage="\n".join(_row_coverage(multisampling, span, "py + 1", 1, 24)),
            results=", ".join(f"lane{lane}_colour, lane{lane}_alive" for lane in range(4)),
            writes="\n".join(_quad_writes(program, layout, multisampling)),
            lane_kept="covered" if history else "keep",
            record="\n".join(line for lane in range(4) for line in _record(
                program, multisampling, "qx + 1" if lane & 1 else "qx", "py + 1" if lane >> 1 else "py",
                f"lane{lane}_colour", lane)) if history else "",
            setup_only_empty=" and planes_ready" if setup_only else "",
            stop_after_raster=_stop(variant, "raster", "continue", 24),
            stop_after_fragment=_stop(variant, "fragment", "continue", 24))
    else:
        inputs, arguments = _input_loads(program, 24, primitive)
        arguments += [user_name("uniform_value", i) for i in range(len(shader.uniforms))]
        by_span = (shader.straight_line and layout == (RGBA8,) and len(shader.colours) == 1  # packed RGBA8 spans
                   and multisampling == SINGLE and not history)
        indent = 20 if by_span else 24
        call_shader = CALL_SHADER.format(
            varying_loads="\n".join(code["varying_loads"]) or "                        pass",
            input_loads="\n".join(inputs) or "                        pass",
            shader_arguments=", ".join(arguments)).strip("\n")
        shading = (SHADE_SPAN if by_span else SHADE_FRAGMENTS).format(
            call_shader=call_shader, coverage="\n".join(_fragment_coverage(multisampling, history)),
            record="\n".join(_record(program, multisampling, "px", "py", "out_color")) if history else "",
            writes="\n".join(_writes(program, layout, multisampling, "py", "px", "out_color", "z24", "kept_samples", 24)),
            stop_after_raster=_stop(variant, "raster", "continue", indent),
            stop_after_fragment=_stop(variant, "fragment", "continue", indent)).strip("\n")
        rows = ROWS.format(planes=planes, shading=shading, interpolate="\n".join(code["interpolate"]) or
                           "                        pass", setup_only_empty=" and planes_ready" if setup_only else "",
                           row_coverage="\n".join(_row_coverage(multisampling, span, "py", "", 20)),
                           plus_centre=_plus_centre(multisampling))
    per_sample = multisampling == PER_SAMPLE
    return LOOP.format(
        parameters=interface.parameter_list,
        rows=rows.strip("\n"),
        pixel_centre="zero" if per_sample else "half",
        primitive_setup=setup.strip("\n").format(  # llvmpipe's snapping and bounds, per sample or per pixel
            snap="snap_at_corner" if per_sample else "snap",
            pixel_bounds="corner_pixel_bounds" if per_sample else "pixel_bounds",
            scissored="leaky_scissored" if per_sample else "scissored"),
        uniform_loads=uniform_loads(program, shader, "    "),
        plane_defaults="\n".join(code["defaults"]) or "            pass",
        span_arrays="\n".join(code["span_arrays"]) or "        pass",
        setup_only_skip=" or planes_ready" if setup_only else "",
    )
