"""Arrays: three lights as uniform arrays summed in a loop (`light_pos[i]`), a float uniform array, a local
array built with `array(float, 4)(...)`, written at a computed index and read in a while loop with break,
and its len(). Set as moderngl sets uniform arrays: `.value = [...]` and `.write(bytes)`. Drawn with a
hand-written GLSL twin (below) and, by tests/conformance/test_translation.py, through the
translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (96, 64)


def vertex(in_pos: vec2, in_normal: vec3) -> {"v_normal": vec3, "v_world": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_normal, vec3(in_pos, 0.0)


def fragment(v_normal: vec3, v_world: vec3, gl_FragCoord: vec4, *, light_pos: array(vec3, 3),
             light_color: array(vec3, 3), weights: array(float, 4)) -> vec4:
    n = normalize(v_normal)
    total = vec3(0.0)
    for i in range(3):
        l = normalize(light_pos[i] - v_world)
        total += light_color[i] * max(dot(n, l), 0.0)
    w = array(float, 4)(0.1, 0.2, 0.3, 0.4)
    w[int(gl_FragCoord.x) % 4] = weights[3]
    k = 0
    acc = 0.0
    while k < len(w):
        if w[k] > 0.35:
            break
        acc += w[k] * weights[k]
        k += 1
    return vec4(total * 0.5 + vec3(acc, float(k) * 0.2, 0.0), 1.0)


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
in vec3 v_normal;
in vec3 v_world;
uniform vec3 light_pos[3];
uniform vec3 light_color[3];
uniform float weights[4];
out vec4 f_color;
void main() {
    vec3 n = normalize(v_normal);
    vec3 total = vec3(0.0);
    for (int i = 0; i < 3; i++) {
        vec3 l = normalize(light_pos[i] - v_world);
        total += light_color[i] * max(dot(n, l), 0.0);
    }
    float w[4] = float[4](0.1, 0.2, 0.3, 0.4);
    w[int(gl_FragCoord.x) % 4] = weights[3];
    int k = 0;
    float acc = 0.0;
    while (k < w.length()) {
        if (w[k] > 0.35) break;
        acc += w[k] * weights[k];
        k += 1;
    }
    f_color = vec4(total * 0.5 + vec3(acc, float(k) * 0.2, 0.0), 1.0);
}
"""


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, -0.4, -0.3, 0.9), (1, -1, 0.5, -0.2, 0.8), (1, 1, 0.3, 0.6, 0.7),
                     (-1, 1, -0.5, 0.4, 0.75)], "f4")[[0, 1, 2, 0, 2, 3]]
    prog = program_pair(ctx, python=(vertex, fragment), glsl=(VERTEX_GLSL, FRAGMENT_GLSL))
    prog["light_pos"].value = [(-1.0, 0.5, 1.5), (1.2, -0.3, 1.0), (0.0, 1.0, 0.4)]
    prog["light_color"].write(np.array([(0.9, 0.3, 0.2), (0.2, 0.8, 0.3), (0.3, 0.4, 1.0)], "f4").tobytes())
    prog["weights"].value = [0.5, 0.25, 0.125, 0.36]
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_normal")]).render()
    return fbo
