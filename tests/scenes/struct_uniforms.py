"""Struct uniforms, set as moderngl sets them, member by member: `prog["sun.direction"]`, an int and a bool
member, a nested struct (`sun.material.shine`), and an array of structs (`prog["lamps[1].colour"]`). Drawn
with a hand-written GLSL twin (below) and, by tests/conformance/test_translation.py, through the
translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


@struct
class Material:
    tint: vec3
    shine: float


@struct
class Sun:
    direction: vec3
    material: Material
    bands: int
    enabled: bool


@struct
class Lamp:
    position: vec3
    colour: vec3


def vertex(in_pos: vec2, in_normal: vec3) -> {"v_normal": vec3, "v_world": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_normal, vec3(in_pos, 0.0)


def fragment(v_normal: vec3, v_world: vec3, *, sun: Sun, lamps: array(Lamp, 2)) -> vec4:
    n = normalize(v_normal)
    colour = vec3(0.0)
    if sun.enabled:
        d = max(dot(n, normalize(sun.direction)), 0.0)
        colour += sun.material.tint * floor(pow(d, sun.material.shine) * float(sun.bands)) / float(sun.bands)
    for i in range(2):
        to_lamp = lamps[i].position - v_world
        colour += lamps[i].colour * max(dot(n, normalize(to_lamp)), 0.0) / (1.0 + dot(to_lamp, to_lamp))
    return vec4(colour, 1.0)


VERTEX_GLSL = """#version 330
in vec2 in_pos;
in vec3 in_normal;
out vec3 v_normal;
out vec3 v_world;
void main() {
    gl_Position = vec4(in_pos, 0.0, 1.0);
    v_normal = in_normal;
    v_world = vec3(in_pos, 0.0);
}
"""

FRAGMENT_GLSL = """#version 330
struct Material { vec3 tint; float shine; };
struct Sun { vec3 direction; Material material; int bands; bool enabled; };
struct Lamp { vec3 position; vec3 colour; };
in vec3 v_normal;
in vec3 v_world;
uniform Sun sun;
uniform Lamp lamps[2];
out vec4 f_color;
void main() {
    vec3 n = normalize(v_normal);
    vec3 colour = vec3(0.0);
    if (sun.enabled) {
        float d = max(dot(n, normalize(sun.direction)), 0.0);
        colour += sun.material.tint * floor(pow(d, sun.material.shine) * float(sun.bands)) / float(sun.bands);
    }
    for (int i = 0; i < 2; i++) {
        vec3 to_lamp = lamps[i].position - v_world;
        colour += lamps[i].colour * max(dot(n, normalize(to_lamp)), 0.0) / (1.0 + dot(to_lamp, to_lamp));
    }
    f_color = vec4(colour, 1.0);
}
"""


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, -0.4, -0.3, 0.9), (1, -1, 0.5, -0.2, 0.8), (1, 1, 0.3, 0.6, 0.7),
                     (-1, 1, -0.5, 0.4, 0.75)], "f4")[[0, 1, 2, 0, 2, 3]]
    prog = program_pair(ctx, python=(vertex, fragment), glsl=(VERTEX_GLSL, FRAGMENT_GLSL))
    prog["sun.direction"].value = (0.3, 0.5, 1.0)
    prog["sun.material.tint"].value = (1.0, 0.8, 0.4)
    prog["sun.material.shine"].value = 3.0
    prog["sun.bands"].value = 5
    prog["sun.enabled"].value = True
    prog["lamps[0].position"].value = (-0.6, 0.4, 0.5)
    prog["lamps[0].colour"].write(np.array([0.2, 0.5, 1.0], "f4").tobytes())
    prog["lamps[1].position"].value = (0.7, -0.5, 0.3)
    prog["lamps[1].colour"].value = (0.9, 0.2, 0.3)
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_normal")]).render()
    return fbo
