"""moderngl 5.13's surface, member by member: every member its stub file gives Context, Framebuffer,
Renderbuffer, VertexArray and Program, and every constant and function of the module, has a line in SURFACE
saying what the emulator does with it, and the claim is checked here:

* DRAWN: it works as on llvmpipe; `by` names the scene (tests/scenes/, each compared byte for byte with
  llvmpipe by tests/conformance/test_scenes.py) or the `gl` test that compares it, which must exist and use it.
  The parts of it that are refused are listed with it (`refused`) and tried.
* REFUSED: using it (or setting it to anything but moderngl's default) raises a pipeline.Error whose message
  names it: tried, and the default tried too where there is one.
* ABSENT: getting it raises AttributeError, as a misspelled name does.
* INERT: it exists and has no effect on pixels by nature (user data, a read-only description, object lifetime);
  the comment says why, and `check` tries what it does do.
* CONSTANT: the same value as moderngl's.

A stub member without a line fails the test (a newer moderngl is noticed), and so does a line for a member the
stub lacks. No OpenGL is needed: only moderngl's Python package is imported, for its values."""
import ast
import inspect
import importlib.metadata
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Callable

import moderngl
import numpy as np
import pytest

import pipeline
from pipeline.glsl import vec2, vec4

REPO = Path(__file__).resolve().parents[3]


def stub_members():
    """{class name or 'module': set of member names} from moderngl's own stub file, found through its
    distribution's file list."""
    stub = Path(importlib.metadata.distribution("moderngl").locate_file("moderngl-stubs/__init__.pyi"))
    tree = ast.parse(stub.read_text())

    def names(body):
        found = set()
        for node in body:
            if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                found.add(node.target.id)
            elif isinstance(node, ast.Assign):
                found.update(t.id for t in node.targets if isinstance(t, ast.Name))
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                found.add(node.name)
        return found

    members = {"module": names(tree.body)}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name in CLASSES:
            members[node.name] = names(node.body)
    return members


# -- the kinds of line

@dataclass(frozen=True)
class Refused:
    probe: Callable          # probe(objects): the refused use
    names: str               # what the Error's message must say
    default: Callable = None  # default(objects): moderngl's default, accepted


@dataclass(frozen=True)
class Drawn:
    by: str                  # "tests/scenes/NAME.py" or "path/test_file.py::test_function" (a gl test)
    mentions: str = None     # what that file says when it uses the member (default: its name)
    refused: tuple = ()      # Refused: its parts the emulator refuses


@dataclass(frozen=True)
class Inert:
    why: str
    check: Callable = None   # check(objects): asserts what it does


class _Absent:
    def __repr__(self):
        return "ABSENT"


class _Constant:
    def __repr__(self):
        return "CONSTANT"


ABSENT, CONSTANT = _Absent(), _Constant()


# -- the objects the lines try things on: a fresh context each time

def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def fragment() -> vec4:
    return vec4(1.0)


def objects():
    ctx = pipeline.create_context()
    fbo = ctx.simple_framebuffer((4, 4))
    fbo.use()
    prog = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    buf = ctx.buffer(np.zeros(6, "f4"))
    vao = ctx.vertex_array(prog, [(buf, "2f", "in_pos")])
    return SimpleNamespace(ctx=ctx, fbo=fbo, rb=fbo.color_attachments[0], depth=fbo.depth_attachment, prog=prog,
                           buf=buf, vao=vao)


def read_only(name, *objects_of):
    """A check: assigning the attribute raises AttributeError, as moderngl's read-only properties do."""
    def check(o):
        for pick in objects_of:
            thing = pick(o)
            with pytest.raises(AttributeError):
                setattr(thing, name, getattr(thing, name))
    return check


def setting(name, value, target=lambda o: o.ctx):
    return lambda o: setattr(target(o), name, value)


def program_with(**kwargs):
    return lambda o: o.ctx.program(**{"vertex_shader": vertex, "fragment_shader": fragment, **kwargs})


def raises(kind, match, probe):
    def check(o):
        with pytest.raises(kind, match=match):
            probe(o)
    return check


def reads(get, expected):
    def check(o):
        assert get(o) == expected
    return check


def all_of(*checks):
    def check(o):
        for c in checks:
            c(o)
    return check


USER_DATA = Inert("user data: stored, never read (moderngl's too)",
                  all_of(*(setting("extra", {"mine": 1}, target) for target in (lambda o: o.ctx, lambda o: o.fbo,
                                                                              lambda o: o.rb, lambda o: o.vao,
                                                                              lambda o: o.prog))))
OWNER = Inert("the context the object was made by")
RELEASE = Inert("object lifetime only: the emulator's objects are Python objects, freed when unreferenced "
                "(moderngl also makes a released object unusable; here it stays usable)")
SCENES = "tests/scenes/"
API = "tests/unit/api/test_context.py::"
MSAA = "tests/conformance/test_msaa.py::test_every_sample_and_the_resolve_as_llvmpipe"

# moderngl's constants the emulator has (pipeline and ctx), and those it lacks
_CONSTANTS = """NOTHING BLEND DEPTH_TEST CULL_FACE RASTERIZER_DISCARD PROGRAM_POINT_SIZE POINTS LINES LINE_LOOP
    LINE_STRIP TRIANGLES TRIANGLE_STRIP TRIANGLE_FAN NEAREST LINEAR NEAREST_MIPMAP_NEAREST LINEAR_MIPMAP_NEAREST
    NEAREST_MIPMAP_LINEAR LINEAR_MIPMAP_LINEAR ZERO ONE SRC_COLOR ONE_MINUS_SRC_COLOR SRC_ALPHA ONE_MINUS_SRC_ALPHA
    DST_ALPHA ONE_MINUS_DST_ALPHA DST_COLOR ONE_MINUS_DST_COLOR FUNC_ADD FUNC_SUBTRACT FUNC_REVERSE_SUBTRACT MIN MAX
    DEFAULT_BLENDING ADDITIVE_BLENDING PREMULTIPLIED_ALPHA FIRST_VERTEX_CONVENTION LAST_VERTEX_CONVENTION""".split()
_ADJACENCY = "LINES_ADJACENCY LINE_STRIP_ADJACENCY TRIANGLES_ADJACENCY TRIANGLE_STRIP_ADJACENCY".split()
# memory barriers (there is no memory_barrier) and PATCHES (there are no tessellation shaders)
_LACKED = """PATCHES VERTEX_ATTRIB_ARRAY_BARRIER_BIT ELEMENT_ARRAY_BARRIER_BIT UNIFORM_BARRIER_BIT
    TEXTURE_FETCH_BARRIER_BIT SHADER_IMAGE_ACCESS_BARRIER_BIT COMMAND_BARRIER_BIT PIXEL_BUFFER_BARRIER_BIT
    TEXTURE_UPDATE_BARRIER_BIT BUFFER_UPDATE_BARRIER_BIT FRAMEBUFFER_BARRIER_BIT TRANSFORM_FEEDBACK_BARRIER_BIT
    ATOMIC_COUNTER_BARRIER_BIT SHADER_STORAGE_BARRIER_BIT ALL_BARRIER_BITS""".split()
# GL handles, debugging labels and groups, limits, extensions, error queries: the emulator has none
_HANDLES = {"mglo": ABSENT, "glo": ABSENT, "label": ABSENT}


CONTEXT = {
    **{name: CONSTANT for name in _CONSTANTS + _ADJACENCY},   # the adjacency modes: render() refuses them
    **{name: ABSENT for name in _LACKED},
    "version_code": Inert("information: 330, the version emulated (llvmpipe's is 450); a plain attribute in "
                          "moderngl too", reads(lambda o: o.ctx.version_code, 330)),
    "gc_mode": Refused(setting("gc_mode", "auto"), "gc_mode", setting("gc_mode", None)),
    "objects": ABSENT, "gc": ABSENT,
    "line_width": Drawn(SCENES + "lines.py"),
    "point_size": Drawn(SCENES + "points.py"),
    "depth_func": Drawn(SCENES + "depth_interpenetration.py",
                        refused=(Refused(setting("depth_func", "<<"), "depth_func"),)),
    "depth_clamp_range": Drawn(SCENES + "depth_clamp.py"),
    "blend_func": Drawn(SCENES + "blending.py", refused=(Refused(setting("blend_func", (1, 12345)), "blend_func"),)),
    "blend_equation": Drawn(SCENES + "blending.py",
                            refused=(Refused(setting("blend_equation", 1), "blend_equation"),)),
    # GL_MULTISAMPLE: per-sample rasterization of a 4x framebuffer when on (notes/llvmpipe-msaa.md section 6)
    "multisample": Drawn(MSAA, "multisample=False", refused=(Refused(setting("multisample", 1), "multisample"),)),
    "provoking_vertex": Drawn(SCENES + "provoking_vertex.py"),
    "polygon_offset": Drawn(SCENES + "polygon_offset.py"),
    "viewport": Drawn(SCENES + "blending.py", "ctx.viewport =",
                      refused=(Refused(setting("viewport", (4, 4)), "viewport"),)),
    "scissor": Drawn(SCENES + "scissor.py"),
    **{name: Inert("llvmpipe's limit, read-only", all_of(reads(lambda o, name=name: getattr(o.ctx, name), 4),
                                                          read_only(name, lambda o: o.ctx)))
       for name in ("max_samples", "max_integer_samples")},
    **{name: ABSENT for name in ("max_texture_units", "max_label_length",
                                 "max_debug_message_length", "max_debug_group_stack_depth", "max_anisotropy",
                                 "default_texture_unit", "screen")},
    "wireframe": Drawn(SCENES + "wireframe.py", refused=(Refused(setting("wireframe", 1), "wireframe"),)),
    "front_face": Drawn(SCENES + "culling.py", refused=(Refused(setting("front_face", "up"), "front_face"),)),
    "cull_face": Drawn(SCENES + "culling.py", refused=(Refused(setting("cull_face", "sideways"), "cull_face"),)),
    # GL_PATCH_VERTICES acts on PATCHES draws only, which need tessellation shaders (refused by ctx.program)
    "patch_vertices": Inert("acts on PATCHES draws only, which the emulator has not",
                            all_of(setting("patch_vertices", 32),
                                   raises(pipeline.Error, "patch_vertices", setting("patch_vertices", 33)))),
    "error": ABSENT, "extensions": ABSENT,
    "info": Inert("information about the implementation; read-only, as moderngl's", read_only("info", lambda o: o.ctx)),
    "includes": Refused(lambda o: o.ctx.includes.update({"common": "float f;"}), "includes",
                        reads(lambda o: o.ctx.includes, {})),
    "mglo": ABSENT,
    "extra": USER_DATA,
    "fbo": Drawn(API + "test_ctx_fbo_is_a_record_and_draws_and_clears_go_to_the_framebuffer_bound", "ctx.fbo ="),
    "supports_labels": ABSENT, "supports_debug_scopes": ABSENT,
    "clear": Drawn(API + "test_ctx_fbo_is_a_record_and_draws_and_clears_go_to_the_framebuffer_bound", "ctx.clear("),
    "enable_only": Drawn(API + "test_enable_only_disable_and_a_clear_under_rasterizer_discard",
                         refused=(Refused(lambda o: o.ctx.enable_only(64), "enable_only"),)),
    "enable": Drawn(SCENES + "culling.py", "ctx.enable(", refused=(Refused(lambda o: o.ctx.enable(64), "enable"),)),
    "disable": Drawn(SCENES + "blending.py", "ctx.disable(",
                     refused=(Refused(lambda o: o.ctx.disable(1 << 20), "disable"),)),
    "enable_direct": ABSENT, "disable_direct": ABSENT,
    # finish() flushes llvmpipe's scene, after which points' draw regions are computed afresh
    "finish": Drawn("tests/conformance/test_points.py::test_the_viewport_bounds_points_as_llvmpipes_draw_regions_do"),
    "copy_buffer": ABSENT,
    "copy_framebuffer": Drawn("tests/conformance/test_render_targets.py::"
                              "test_copy_framebuffer_converts_as_glblitframebuffer"),
    "detect_framebuffer": ABSENT, "memory_barrier": ABSENT,
    "buffer": Drawn(API + "test_buffer_write_between_draws_is_seen", "ctx.buffer("),
    "external_buffer": ABSENT, "external_texture": ABSENT,
    "texture": Drawn("tests/unit/api/test_textures.py::test_texels_written_are_read_back_as_in_moderngl",
                     "ctx.texture(", refused=(
                         Refused(lambda o: o.ctx.texture((2, 2), 4, samples=3), "samples"),
                         Refused(lambda o: o.ctx.texture((2, 2), 4, internal_format=0x8058), "internal_format"),
                         Refused(lambda o: o.ctx.texture((2, 2), 4, renderbuffer=True), "renderbuffer"))),
    "texture_array": Drawn("tests/unit/api/test_texture_targets.py::test_array_layers_written_and_read_back_as_in_"
                           "moderngl"),
    "texture3d": Drawn("tests/unit/api/test_texture_targets.py::test_3d_slices_written_and_read_back_as_in_moderngl"),
    "texture_cube": Drawn("tests/unit/api/test_texture_targets.py::test_cube_faces_written_and_read_back_as_in_"
                          "moderngl", refused=(Refused(lambda o: o.ctx.texture_cube((2, 2), 4, internal_format=0x8058),
                                                       "internal_format"),)),
    "depth_texture": Drawn("tests/unit/api/test_texture_targets.py::test_depth_texels_are_stored_as_z24_and_read_back_"
                           "as_in_moderngl", refused=(
                               Refused(lambda o: o.ctx.depth_texture((2, 2), samples=8), "samples"),
                               Refused(lambda o: o.ctx.depth_texture((2, 2), renderbuffer=True), "renderbuffer"))),
    "depth_texture_cube": Drawn("tests/unit/api/test_texture_targets.py::test_depth_cube_faces_are_stored_as_z24_and_"
                                "read_back_as_in_moderngl"),
    "vertex_array": Drawn(API + "test_vertex_arrays_as_moderngl_makes_them", "ctx.vertex_array("),
    "_vertex_array": Drawn(API + "test_vertex_arrays_as_moderngl_makes_them", "skip_errors=True"),
    "simple_vertex_array": Drawn(API + "test_vertex_arrays_as_moderngl_makes_them"),
    "program": Drawn("tests/unit/api/test_fragment_outputs.py::test_missing_components_are_written_as_zero_as_"
                     "llvmpipe_writes_them", "program_pair(", refused=(
                         *(Refused(program_with(**{stage: fragment}), stage)
                           for stage in ("geometry_shader", "tess_control_shader", "tess_evaluation_shader",
                                         "task_shader", "mesh_shader")),
                         Refused(program_with(fragment_shader=None), "fragment_shader"),
                         Refused(program_with(varyings=("gl_Position",)), "varyings", program_with(varyings=())),
                         Refused(program_with(attributes=("in_pos",)), "attributes", program_with(attributes=None)),
                         # the locations the outputs have anyway are accepted
                         Refused(program_with(fragment_outputs={"frag_color": 1}), "fragment_outputs",
                                 program_with(fragment_outputs={"frag_color": 0})),
                         Refused(program_with(fragment_outputs={"f_color": 0}), "fragment_outputs",
                                 program_with(fragment_outputs={})))),
    "query": ABSENT, "scope": ABSENT,
    "simple_framebuffer": Drawn(API + "test_masks_and_read_options", refused=(
        Refused(lambda o: o.ctx.simple_framebuffer((2, 2), samples=3), "samples"),)),
    "framebuffer": Drawn("tests/conformance/test_render_targets.py::test_mixed_formats_as_llvmpipe_writes_them",
                         "ctx.framebuffer("),
    "empty_framebuffer": ABSENT,
    # samples 0 (1x) and, as in llvmpipe, 1, 2 and 4 (all 4x MSAA, notes/llvmpipe-msaa.md section 1)
    "renderbuffer": Drawn("tests/conformance/test_render_targets.py::test_mixed_formats_as_llvmpipe_writes_them",
                          "ctx.renderbuffer(", refused=(
                              Refused(lambda o: o.ctx.renderbuffer((2, 2), samples=3), "samples"),
                              Refused(lambda o: o.ctx.renderbuffer((2, 2), samples=8), "samples"))),
    "depth_renderbuffer": Drawn("tests/conformance/test_render_targets.py::test_mixed_formats_as_llvmpipe_writes_them",
                                "ctx.depth_renderbuffer(", refused=(
                                    Refused(lambda o: o.ctx.depth_renderbuffer((2, 2), samples=16), "samples"),)),
    "compute_shader": ABSENT,
    "sampler": Drawn(SCENES + "texture_wraps.py", "ctx.sampler(", refused=(
        Refused(lambda o: o.ctx.sampler(anisotropy=4.0), "anisotropy"),)),
    "clear_samplers": Drawn(API + "test_clear_samplers_gives_the_units_back_to_their_textures"),
    "core_profile_check": ABSENT,
    "__enter__": ABSENT, "__exit__": ABSENT,            # the emulator has no current context to make
    "release": RELEASE,
    "clear_errors": ABSENT, "debug_scope": ABSENT,
}

FRAMEBUFFER = {
    "viewport": Drawn(API + "test_viewport_belongs_to_the_framebuffer_and_clear_ignores_it", refused=(
        Refused(setting("viewport", (4, 4), lambda o: o.fbo), "viewport"),)),
    "scissor": Drawn(SCENES + "scissor.py", refused=(
        Refused(setting("scissor", (0, 0, -1, 2), lambda o: o.fbo), "scissor"),)),
    "color_mask": Drawn(API + "test_color_mask_takes_effect_at_use_or_clear_as_in_moderngl", refused=(
        Refused(setting("color_mask", (True, False), lambda o: o.fbo), "color_mask"),)),
    "depth_mask": Drawn(API + "test_another_framebuffers_clear_leaves_its_depth_mask_colour_mask_and_scissor_set",
                        refused=(Refused(setting("depth_mask", 0, lambda o: o.fbo), "depth_mask"),)),
    # what the framebuffer was made of: read-only, as in moderngl
    **{name: Inert("a read-only description of the attachments", read_only(name, lambda o: o.fbo))
       for name in ("width", "height", "size", "samples", "color_attachments", "depth_attachment")},
    "bits": ABSENT,
    **_HANDLES,
    "ctx": OWNER, "extra": USER_DATA,
    "clear": Drawn(API + "test_viewport_belongs_to_the_framebuffer_and_clear_ignores_it", ".clear("),
    "use": Drawn(API + "test_viewport_belongs_to_the_framebuffer_and_clear_ignores_it", ".use()"),
    "read": Drawn(API + "test_masks_and_read_options", ".read("),
    "read_into": ABSENT,
    "release": RELEASE,
}

RENDERBUFFER = {
    **{name: Inert("a read-only description of its storage", read_only(name, lambda o: o.rb, lambda o: o.depth))
       for name in ("width", "height", "size", "samples", "components", "depth", "dtype")},
    **_HANDLES,
    "ctx": OWNER, "extra": USER_DATA,
    "release": RELEASE,
}

VERTEX_ARRAY = {
    "scope": ABSENT,
    "mode": Drawn(API + "test_vertex_arrays_as_moderngl_makes_them", "mode="),
    # what the vertex array was made with: read-only, as in moderngl
    **{name: Inert("a read-only description of what it was made with", read_only(name, lambda o: o.vao))
       for name in ("program", "index_buffer", "index_element_size")},
    "vertices": Drawn(API + "test_vertex_arrays_as_moderngl_makes_them", "vao.vertices ="),
    "instances": Drawn(SCENES + "instancing.py"),
    **_HANDLES,
    "ctx": OWNER, "extra": USER_DATA,
    "render": Drawn(API + "test_triangle_strip_and_fan_with_first", ".render(", refused=(
        Refused(lambda o: o.vao.render(moderngl.TRIANGLES_ADJACENCY), "TRIANGLES_ADJACENCY"),)),
    "render_indirect": ABSENT, "transform": ABSENT, "bind": ABSENT,
    "release": RELEASE,
}

PROGRAM = {
    "__getitem__": Drawn("tests/unit/api/test_uniform_arrays.py::test_uniform_arrays_read_and_write_as_in_moderngl",
                         'prog["'),
    "__setitem__": Drawn(SCENES + "varyings.py", 'prog["panel"] = '),
    "__iter__": Drawn("tests/unit/api/test_uniform_arrays.py::test_struct_uniforms_are_their_members_as_in_moderngl",
                      "for name in prog"),
    # as moderngl's for a program with a fragment shader and no geometry shader, the only kind made here
    **{name: Inert("describes the program", reads(lambda o, name=name: getattr(o.prog, name), value))
       for name, value in (("is_transform", False), ("geometry_input", None), ("geometry_output", None),
                           ("geometry_vertices", 0))},
    **_HANDLES,
    "ctx": OWNER, "extra": USER_DATA,
    "get": Inert("a lookup of the members, as __getitem__'s",
                 all_of(reads(lambda o: o.prog.get(key="in_pos", default=None).location, 0),
                        reads(lambda o: o.prog.get("nope", 7), 7))),
    "draw_mesh_tasks": ABSENT, "draw_mesh_tasks_indirect": ABSENT, "draw_mesh_tasks_indirect_count": ABSENT,
    "release": RELEASE,
}

MODULE = {
    **{name: CONSTANT for name in _CONSTANTS},
    **{name: CONSTANT for name in _ADJACENCY},            # render() refuses them (no geometry shaders)
    **{name: ABSENT for name in _LACKED},
    "create_context": Inert("the emulator's entry point: takes its own debug= and stage_timing=, not moderngl's "
                            "require/standalone/share/backend (TypeError)",
                            raises(TypeError, "standalone", lambda o: pipeline.create_context(standalone=True))),
    "create_standalone_context": ABSENT, "init_context": ABSENT, "get_context": ABSENT, "detect_format": ABSENT,
}

CLASSES = {"Context": CONTEXT, "Framebuffer": FRAMEBUFFER, "Renderbuffer": RENDERBUFFER,
           "VertexArray": VERTEX_ARRAY, "Program": PROGRAM}
SURFACE = {**CLASSES, "module": MODULE}
TARGETS = {"Context": lambda o: o.ctx, "Framebuffer": lambda o: o.fbo, "Renderbuffer": lambda o: o.rb,
           "VertexArray": lambda o: o.vao, "Program": lambda o: o.prog, "module": lambda o: pipeline}
MODERNGL = {"Context": moderngl.Context, "module": moderngl}


def test_every_member_of_the_stub_has_a_line_and_every_line_a_member():
    stub = stub_members()
    assert set(stub) == set(SURFACE)
    for owner, table in SURFACE.items():
        missing, stale = sorted(stub[owner] - set(table)), sorted(set(table) - stub[owner])
        assert not missing, f"{owner}: moderngl's stub has members the table lacks: {missing}"
        assert not stale, f"{owner}: the table has members moderngl's stub lacks: {stale}"


LINES = [(owner, name, line) for owner, table in SURFACE.items() for name, line in table.items()]


@pytest.mark.parametrize("owner, name, line", LINES, ids=[f"{owner}.{name}" for owner, name, _ in LINES])
def test_the_line_is_true(owner, name, line):
    o = objects()
    target = TARGETS[owner](o)
    if line is ABSENT:
        assert not hasattr(target, name), f"{owner}.{name} exists, but the table says it is absent"
    elif line is CONSTANT:
        assert getattr(target, name) == getattr(MODERNGL[owner], name)
    elif isinstance(line, Inert):
        assert hasattr(target, name) and line.why
        if line.check is not None:
            line.check(o)
    elif isinstance(line, Refused):
        _refused(line, o)
    else:
        assert isinstance(line, Drawn)
        assert hasattr(target, name)
        _compared_with_llvmpipe(line.by, line.mentions or name.strip("_"))
        for part in line.refused:
            _refused(part, objects())


def _refused(line, o):
    if line.default is not None:
        line.default(o)
    with pytest.raises(pipeline.Error) as caught:
        line.probe(o)
    assert line.names in str(caught.value), f"the message does not name {line.names!r}: {caught.value}"


def _compared_with_llvmpipe(by, mentions):
    """`by` exists and compares with llvmpipe: a scene (tests/conformance/test_scenes.py draws every one on both),
    or a test function marked gl (itself or its module); and its file uses the member."""
    path, _, function = by.partition("::")
    source = (REPO / path).read_text()
    assert mentions in source, f"{path} does not say {mentions!r}"
    if not function:
        assert path.startswith(SCENES) and not Path(path).name.startswith("_"), f"{path} is not a scene"
        return
    tree = ast.parse(source)
    module_gl = any(isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "pytestmark" for t in node.targets)
                    and "mark.gl" in ast.unparse(node.value) for node in tree.body)
    found = [node for node in tree.body if isinstance(node, ast.FunctionDef) and node.name == function]
    assert found, f"{path} has no {function}"
    assert module_gl or any("mark.gl" in ast.unparse(d) for d in found[0].decorator_list), \
        f"{by} is not a gl test: it does not compare with llvmpipe"


# -- what the fixes of accepted-but-ignored members do, beyond the lines' tries

def test_settings_are_checked_when_set_as_moderngl_checks_them():
    o = objects()
    with pytest.raises(ValueError, match="Valid  gc modes"):      # moderngl's ValueError
        o.ctx.gc_mode = "sometimes"
    assert o.ctx.gc_mode is None
    with pytest.raises(pipeline.Error, match="the depth_mask must be a bool not int"):    # moderngl's message
        o.fbo.depth_mask = 1
    with pytest.raises(pipeline.Error, match="ctx.patch_vertices must be an integer from 1 to 32"):
        o.ctx.patch_vertices = 0
    o.ctx.cull_face, o.ctx.front_face = "front_and_back", "cw"
    assert (o.ctx.cull_face, o.ctx.front_face) == ("front_and_back", "cw")
    with pytest.raises(pipeline.Error, match="ctx.disable: unknown flag bits 0x40"):
        o.ctx.disable(moderngl.BLEND | 64)
    with pytest.raises(ValueError, match="varyings_capture_mode"):   # moderngl's ValueError
        o.ctx.program(vertex_shader=vertex, fragment_shader=fragment, varyings_capture_mode="mixed")


def test_renderbuffers_report_what_moderngl_reports():
    o = objects()
    assert (o.depth.dtype, o.depth.components, o.depth.samples, o.depth.depth) == ("f4", 1, 0, True)
    assert (o.rb.dtype, o.rb.components, o.rb.samples, o.rb.depth) == ("f1", 4, 0, False)


def test_buffers_take_moderngls_sizes_as_text_and_their_usage_hint_is_read_only():
    o = objects()
    for text in ("12", "3B", "1KB", "2MB"):
        assert o.ctx.buffer(reserve=text).size == moderngl.mgl.strsize(text)
    for text in ("1K", "0", "1kb", "1KB2"):
        with pytest.raises(pipeline.Error, match="reserve="):
            o.ctx.buffer(reserve=text)
    with pytest.raises(AttributeError):
        o.buf.dynamic = True


def test_ctx_fbo_is_a_record_and_use_binds():
    o = objects()
    other = o.ctx.simple_framebuffer((2, 2))
    o.ctx.fbo = other
    assert o.ctx.viewport == (0, 0, 4, 4) and o.ctx._bound is o.fbo
    other.use()
    assert o.ctx.fbo is other and o.ctx._bound is other and o.ctx.viewport == (0, 0, 2, 2)


def test_a_one_attachment_clear_sets_every_draw_buffers_colour_mask():
    """moderngl's clear() of a framebuffer of one attachment calls glColorMask, which sets every draw buffer's
    mask; of several, glColorMaski for each of its own. The colour mask of a bound framebuffer of several
    attachments reaches GL at once (one attachment's at the next use() or clear())."""
    o = objects()
    o.fbo.color_mask = (False, True, False, True)
    assert o.ctx._color_masks[0] == (True,) * 4
    o.fbo.clear()
    assert o.ctx._color_masks == [(False, True, False, True)] * len(o.ctx._color_masks)
    several = o.ctx.framebuffer([o.ctx.renderbuffer((4, 4)), o.ctx.renderbuffer((4, 4))])
    several.use()
    several.color_mask = ((True, True, True, False), (False, False, False, True))
    assert o.ctx._color_masks[:3] == [(True, True, True, False), (False, False, False, True),
                                      (False, True, False, True)]


def test_vertex_arrays_count_their_vertices_when_made_as_moderngl():
    o = objects()
    per_instance = o.ctx.buffer(np.zeros(4, "f4"))
    assert o.vao.vertices == 3
    o.buf.orphan(48)
    assert o.vao.vertices == 3
    o.vao.vertices, o.vao.instances = 6, 2.0
    assert (o.vao.vertices, o.vao.instances) == (6, 2)
    # a per-instance buffer first: moderngl cannot tell the count (its render() raises)
    skipped = o.ctx.vertex_array(o.prog, [(per_instance, "2f /i", "in_other"), (o.buf, "2f", "in_pos")],
                                 skip_errors=True)
    assert skipped.vertices == -1
    with pytest.raises(pipeline.Error, match="cannot detect the number of vertices"):
        skipped.render()


@pytest.mark.parametrize("owner", CLASSES)
def test_methods_take_moderngls_parameters(owner):
    """Each method both have takes moderngl's parameters, in its order, positionally or by name (moderngl's
    Python methods, read with inspect: no OpenGL needed)."""
    o = objects()
    theirs, ours = getattr(moderngl, owner), type(TARGETS[owner](o))
    differ = []
    for name, line in SURFACE[owner].items():
        if line is ABSENT or not callable(getattr(theirs, name, None)) or isinstance(getattr(theirs, name), type):
            continue
        expected, actual = inspect.signature(getattr(theirs, name)), inspect.signature(getattr(ours, name))
        if str(expected) != str(actual):
            differ.append(f"{owner}.{name}{actual}: moderngl's is {name}{expected}")
    assert not differ, "\n".join(differ)
