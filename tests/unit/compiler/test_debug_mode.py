"""debug=True runs the shaders and the stage loops as plain Python: the same bytes as the compiled
pipeline (and so as llvmpipe), slowly, with the user's own functions on the stack."""
import numpy as np
import pytest

import pipeline
from pipeline.glsl import discard, vec3, vec4
from pipeline.tools.scene import load_scene
from tests.helpers import SCENES



def vertex(in_pos: vec3, in_color: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_color


def fragment(v_color: vec3, gl_FragCoord: vec4) -> vec4:
    if gl_FragCoord.x < 4.0:
        discard()
    return vec4(v_color * 0.5 + 0.25, 1.0)


def render(ctx):
    rng = np.random.default_rng(7)
    data = np.concatenate([rng.uniform(-1.2, 1.2, (12, 2)), rng.uniform(-1, 1, (12, 1)), rng.random((12, 3))], 1)
    prog = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    vao = ctx.vertex_array(prog, [(ctx.buffer(data.astype("f4")), "3f 3f", "in_pos", "in_color")])
    fbo = ctx.simple_framebuffer((16, 12))
    fbo.use()
    fbo.clear(0.1, 0.2, 0.3, 1.0)
    ctx.enable(pipeline.DEPTH_TEST)
    vao.render()
    return fbo.read(components=4)


def test_debug_mode_matches_compiled():
    compiled = render(pipeline.create_context())
    debugged = render(pipeline.create_context(debug=True))
    assert debugged == compiled
    pixels = np.frombuffer(compiled, np.uint8).reshape(12, 16, 4)
    assert (pixels[:, :4] == [26, 51, 76, 255]).all()  # discarded: the clear colour stays


def test_debug_mode_calls_the_users_function(monkeypatch):
    calls = []

    def spy(v_color: vec3, gl_FragCoord: vec4) -> vec4:
        calls.append(gl_FragCoord)   # not shader code: let through in debug mode only
        return vec4(v_color, 1.0)

    monkeypatch.setitem(globals(), "fragment", spy)
    render(pipeline.create_context(debug=True))
    assert calls and all(isinstance(c, vec4) for c in calls)


@pytest.mark.parametrize("name", ["reduction_order", "varyings", "lit_spheres", "perspective_plane",
                                  "discard_fragcoord", "one_source", "rounding_sensitive",
                                  "component_writes", "integer_bits", "arrays", "exact_builtins", "structs",
                                  "struct_uniforms", "relational", "int_varyings", "integer_vectors", "denormals", "constant_folds", "through_locals", "module_constants",
                                  "texture_lookups", "texture_levels", "integer_textures", "derivatives",
                                  "texture_minification", "texture_gradients", "vertex_textures", "cube_maps", "texture_arrays",
                                  "volume_textures", "shadow_lookups", "texture_offsets", "blending", "scissor", "polygon_offset",
                                  "provoking_vertex", "depth_clamp", "points", "lines", "wireframe",
                                  "particles"])
def test_debug_mode_draws_scenes_as_compiled(name):
    """Scenes whose bytes are llvmpipe's when compiled (tests/conformance/test_scenes.py) draw the same in
    debug mode: sums grouped as Mesa groups them (compiler/reassociate.py), interpolation in float32."""
    scene = load_scene(SCENES / f"{name}.py")
    compiled = scene.render(pipeline.create_context()).read(components=4)
    debugged = scene.render(pipeline.create_context(debug=True)).read(components=4)
    assert debugged == compiled
