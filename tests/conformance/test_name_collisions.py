"""A shader's names can never meet the names inside the generated stage loops (issue 7): programs whose
attributes, varyings and uniforms are named after every identifier of the generated code (and the names a
shader-toy author reaches for first) draw byte for byte as llvmpipe draws their GLSL twins.

Every identifier comes from the generated source itself, so a template that gains a local is covered
without editing this test. Attributes are bound in the vertex loop, so each identifier of the vertex loop
and of the module is an attribute once; each identifier is a varying once and a uniform (of both shaders)
once. Programs take turns at straight-line shading (over spans), shading with a branch (fragment by fragment)
and shading with a derivative (over 2x2 quads): the three fragment-loop paths."""
import ast
import importlib.util
import keyword

import numpy as np
import pytest

from pipeline.api.constants import LINES, POINTS, TRIANGLES
from pipeline.raster.multisample import PER_SAMPLE, PIXEL_ON_SAMPLES, SINGLE
from pipeline.fragment.render_targets import RGBA8, RenderTarget
from pipeline.compiler import kernel_module
from pipeline.compiler.link import link
from pipeline.tools.scene import is_emulator, render_both
from tests.shaders_for_tests import straight_line, with_branch, with_derivative

COMMON = {"t", "time", "width", "height", "color", "depth", "scale", "row", "x", "y", "i", "n", "mode", "start",
          "end", "count", "viewport"}

# Names GLSL 3.30 keeps for itself (section 3.6 keywords and reserved words) or for its built-in
# functions (section 8): a GLSL twin cannot declare them, so they cannot be tested against OpenGL.
GLSL_KEYWORDS = set("""attribute const uniform varying layout centroid flat smooth noperspective break continue do
for while switch case default if else in out inout float int void bool true false invariant discard return mat2
mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2
bvec3 bvec4 uint uvec2 uvec3 uvec4 lowp mediump highp precision struct common partition active asm class union
enum typedef template this packed goto inline noinline volatile public static extern external interface long
short double half fixed unsigned superp input output hvec2 hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4
sampler3DRect filter image1D image2D image3D imageCube sizeof cast namespace using row_major patch sample
subroutine""".split())
GLSL_FUNCTIONS = set("""radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2
log2 sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep
isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat length distance dot cross normalize
faceforward reflect refract matrixCompMult outerProduct transpose determinant inverse lessThan lessThanEqual
greaterThan greaterThanEqual equal notEqual any all not textureSize texture textureProj textureLod textureOffset
texelFetch texelFetchOffset textureProjOffset textureLodOffset textureProjLod textureProjLodOffset textureGrad
textureGradOffset textureProjGrad textureProjGradOffset dFdx dFdy fwidth noise1 noise2 noise3 noise4 EmitVertex
EndPrimitive""".split())

ATTRIBUTES_PER_PROGRAM = 16   # GL_MAX_VERTEX_ATTRIBS on llvmpipe
VARYINGS_PER_PROGRAM = 60     # float varyings, within GL 3.3's 64 components


def _testable(name):
    return not (keyword.iskeyword(name) or name in GLSL_KEYWORDS or name in GLSL_FUNCTIONS
                or name.startswith("gl_") or "__" in name or name.startswith("user_"))


def generated_identifiers():
    """(identifiers of the vertex loop and the module, identifiers of the whole generated module), for the
    three fragment-loop paths, with points and lines, into a float attachment, and multisampled."""
    vertex_scope, everything = set(), set()
    float_target = (RenderTarget("f4", 4),)
    for shaders, quads, layout, primitive, multisampling in (
            (straight_line, False, (RGBA8,), TRIANGLES, SINGLE),
            (with_branch, False, float_target, TRIANGLES, PER_SAMPLE),
            (with_derivative, True, (RGBA8,), TRIANGLES, PER_SAMPLE),
            (straight_line, False, (RGBA8,), POINTS, PIXEL_ON_SAMPLES),
            (with_derivative, True, float_target, LINES, SINGLE),
            (with_derivative, True, float_target, POINTS, PIXEL_ON_SAMPLES)):
        program = link(shaders.vertex, shaders.fragment)
        tree = ast.parse(kernel_module._module_source(program, "0" * 24, "output", quads, layout, primitive,
                                                      multisampling))
        names = lambda node: {n.id for n in ast.walk(node) if isinstance(n, ast.Name)} | {
            a.arg for n in ast.walk(node) if isinstance(n, ast.FunctionDef) for a in n.args.args} | {
            (alias.asname or alias.name).split(".")[0] for n in ast.walk(node)
            if isinstance(n, (ast.Import, ast.ImportFrom)) for alias in n.names}
        module_level = names(ast.Module([n for n in tree.body if not isinstance(n, ast.FunctionDef)], []))
        vertex_loop = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "run_vertex_shader")
        vertex_scope |= module_level | names(vertex_loop)
        everything |= names(tree)
    vertex_scope.discard("*")
    everything.discard("*")
    return sorted(filter(_testable, vertex_scope | COMMON)), sorted(filter(_testable, everything | COMMON))


def _chunks(names, size):
    """The names in groups of at most `size`, none of one alone (a program's attributes are a position and at
    least one float): a last group of one takes the previous group's last name."""
    chunks = [names[i:i + size] for i in range(0, len(names), size)]
    if len(chunks) > 1 and len(chunks[-1]) == 1:
        chunks[-1].insert(0, chunks[-2].pop())
    return chunks


def _programs():
    """(attributes, varyings, uniforms, shading) of each program, until every identifier has been each."""
    vertex_names, all_names = generated_identifiers()
    attribute_sets = _chunks(vertex_names, ATTRIBUTES_PER_PROGRAM)
    not_yet_varyings = list(all_names)
    roles = []
    while len(roles) < len(attribute_sets) or not_yet_varyings:
        attributes = attribute_sets[len(roles) % len(attribute_sets)]
        varyings = [n for n in not_yet_varyings if n not in attributes][:VARYINGS_PER_PROGRAM]
        not_yet_varyings = [n for n in not_yet_varyings if n not in varyings]
        varyings += [n for n in all_names if n not in attributes and n not in varyings][:max(0, 2 - len(varyings))]
        roles.append((attributes, varyings))
    uniforms = [[] for _ in roles]   # each name a uniform once, in a program where it has no other role
    for k, name in enumerate(all_names):
        j = k % len(roles)
        while name in roles[j][0] or name in roles[j][1]:
            j = (j + 1) % len(roles)
        uniforms[j].append(name)
    return [(a, v, u, ("straight", "branch", "quads")[j % 3]) for j, ((a, v), u) in enumerate(zip(roles, uniforms))], \
        all_names


def _sources(attributes, varyings, uniforms, shading):
    """The Python shaders and their GLSL twin: the same arithmetic, in the same order."""
    position, floats = attributes[0], attributes[1:]
    carried = varyings[:-1]   # varying k carries an attribute; the last one the vertex shader's uniform sum
    total = varyings[-1]
    uniform_sum = " + ".join(f"{u} * {1.0 + k % 3}" for k, u in enumerate(uniforms))
    # the last varying also reads every attribute, so that OpenGL keeps them all
    total_value = f"{uniform_sum} + ({' + '.join(floats)}) * 0.0009765625"
    carried_sum = " + ".join(carried)
    python_uniforms = ", ".join(f"{u}: float" for u in uniforms)
    python = [
        "from pipeline.glsl import *", "", "",
        f"def vertex({position}: vec2, {', '.join(f'{a}: float' for a in floats)}, *, {python_uniforms}) -> "
        "{" + ", ".join(f'"{v}": float' for v in varyings) + "}:",
        f"    return (vec4({position}, 0.0, 1.0), "
        + "".join(f"{floats[k % len(floats)]} + {k * 0.0078125}, " for k in range(len(carried)))
        + f"{total_value})", "", "",
        f"def fragment({', '.join(f'{v}: float' for v in varyings)}, gl_FragCoord: vec4, *, {python_uniforms}) "
        "-> vec4:",
        f"    r = ({carried_sum}) * 0.03125 + gl_FragCoord.x * 0.001953125",
    ]
    if shading == "branch":
        python += [f"    if {carried[0]} > 0.25:", "        r = r * 0.5"]
    if shading == "quads":
        python += ["    r = r + dFdx(r) * 0.5"]
    python += [f"    return vec4(r, ({uniform_sum}) * 0.5, {total} * 0.5, 1.0)", ""]
    glsl_uniforms = "".join(f"uniform float {u};\n" for u in uniforms)
    vertex_glsl = ("#version 330\n" + f"in vec2 {position};\n" + "".join(f"in float {a};\n" for a in floats)
                   + glsl_uniforms + "".join(f"out float {v};\n" for v in varyings) + "void main() {\n"
                   + f"    gl_Position = vec4({position}, 0.0, 1.0);\n"
                   + "".join(f"    {v} = {floats[k % len(floats)]} + {k * 0.0078125};\n" for k, v in enumerate(carried))
                   + f"    {total} = {total_value};\n}}\n")
    fragment_glsl = ("#version 330\n" + glsl_uniforms + "".join(f"in float {v};\n" for v in varyings)
                     + "out vec4 f_color;\nvoid main() {\n"
                     + f"    float r = ({carried_sum}) * 0.03125 + gl_FragCoord.x * 0.001953125;\n"
                     + (f"    if ({carried[0]} > 0.25) r = r * 0.5;\n" if shading == "branch" else "")
                     + ("    r = r + dFdx(r) * 0.5;\n" if shading == "quads" else "")
                     + f"    f_color = vec4(r, ({uniform_sum}) * 0.5, {total} * 0.5, 1.0);\n}}\n")
    return "\n".join(python), vertex_glsl, fragment_glsl


def test_every_generated_identifier_is_tested():
    programs, all_names = _programs()
    assert COMMON <= set(all_names)
    assert {n for p in programs for n in p[1]} == set(all_names)   # every name is a varying once
    assert sorted(n for p in programs for n in p[2]) == all_names      # and a uniform once
    vertex_names, _ = generated_identifiers()
    assert {n for p in programs for n in p[0]} == set(vertex_names)  # and an attribute, if the vertex loop sees it


@pytest.mark.gl
@pytest.mark.parametrize("index", range(len(_programs()[0])))
def test_user_names_draw_as_llvmpipe(index, tmp_path):
    attributes, varyings, uniforms, shading = _programs()[0][index]
    python, vertex_glsl, fragment_glsl = _sources(attributes, varyings, uniforms, shading)
    path = tmp_path / f"collision_shaders_{index}.py"
    path.write_text(python)
    spec = importlib.util.spec_from_file_location(f"collision_shaders_{index}", path)
    shaders = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(shaders)
    rng = np.random.default_rng(index)
    corners = np.array([[-0.9, -0.9], [0.95, -0.7], [-0.2, 0.92], [0.9, 0.9], [-0.95, 0.3], [0.4, -0.95]], "f4")
    values = (rng.integers(0, 64, (len(corners), len(attributes) - 1)) / 128).astype("f4")
    vertices = np.concatenate([corners, values], axis=1)

    class Scene:
        @staticmethod
        def render(ctx):
            if is_emulator(ctx):
                prog = ctx.program(vertex_shader=shaders.vertex, fragment_shader=shaders.fragment)
            else:
                prog = ctx.program(vertex_shader=vertex_glsl, fragment_shader=fragment_glsl)
            for k, name in enumerate(uniforms):
                prog[name].value = (k % 50 + 1) / 8192
            fmt = "2f " + " ".join("f" for _ in attributes[1:])
            vao = ctx.vertex_array(prog, [(ctx.buffer(vertices.tobytes()), fmt, *attributes)])
            multisampled = index % 2 == 1          # every other program also through the 4x loop's names
            fbo = ctx.simple_framebuffer((64, 48), samples=4 if multisampled else 0)
            fbo.use()
            fbo.clear(0.0, 0.0, 0.0, 0.0)
            vao.render()
            if not multisampled:
                return fbo
            resolved = ctx.simple_framebuffer((64, 48))
            ctx.copy_framebuffer(resolved, fbo)
            return resolved

    emulator, reference = render_both(Scene)
    assert np.array_equal(emulator, reference), f"{np.mean(emulator == reference):.1%} of bytes match"
