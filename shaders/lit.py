"""Per-pixel Blinn-Phong lighting: the twin of glsl_reference/lit.vert and lit.frag.

Vertex: the position to clip space (mvp) and to world space (model), the normal to world space
(normal_matrix, the inverse transpose of model's upper 3x3), the colour passed on.
Fragment: one directional light (light_dir points *towards* the light), diffuse = max(n.l, 0),
specular = pow(max(n.h, 0), shininess) with the halfway vector h = normalize(l + v), only on lit
faces; colour = mix(ambient * c, c, diffuse) + 0.5 * specular, clamped to [0, 1].
"""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_normal: vec3, in_color: vec3, *, mvp: mat4, model: mat4,
           normal_matrix: mat3) -> {"v_normal": vec3, "v_world": vec3, "v_color": vec3}:
    gl_Position = mvp * vec4(in_pos, 1.0)
    v_normal = normal_matrix * in_normal
    v_world = (model * vec4(in_pos, 1.0)).xyz
    v_color = in_color
    return gl_Position, v_normal, v_world, v_color


def fragment(v_normal: vec3, v_world: vec3, v_color: vec3, *, light_dir: vec3, eye_pos: vec3,
             ambient: float, shininess: float) -> vec4:
    n = normalize(v_normal)
    l = normalize(light_dir)
    v = normalize(eye_pos - v_world)
    h = normalize(l + v)
    diffuse = max(dot(n, l), 0.0)
    specular = 0.0
    if diffuse > 0.0:
        specular = pow(max(dot(n, h), 0.0), shininess)
    colour = mix(v_color * ambient, v_color, diffuse) + vec3(0.5 * specular)
    return vec4(clamp(colour, 0.0, 1.0), 1.0)
