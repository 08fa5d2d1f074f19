"""Environment (reflection) mapping with a cube map: the twin of glsl_reference/environment_mapped.vert and
environment_mapped.frag.

The course's environment map: the world around the object, stored as a texture "at infinity" and looked up
by direction. Here it is a cube map, indexed by the mirror direction r = v - 2 (v . n) n of the view ray v
about the surface normal n, and mixed with the surface's own colour by Schlick's approximation of the
Fresnel coefficient, k = F0 + (1 - F0) (1 - cos theta)^5: more reflection at grazing angles.
Vertex: the position to clip space (mvp) and to world space (model), the normal to world space
(normal_matrix).
Fragment: the reflected direction's texel from the cube map (its level of detail from the direction's
derivatives over the 2x2 quad), mixed with base_color by the Fresnel coefficient.
"""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_normal: vec3, *, mvp: mat4, model: mat4, normal_matrix: mat3
           ) -> {"v_world": vec3, "v_normal": vec3}:
    return mvp * vec4(in_pos, 1.0), (model * vec4(in_pos, 1.0)).xyz, normal_matrix * in_normal


def fragment(v_world: vec3, v_normal: vec3, *, environment: samplerCube, eye_pos: vec3, base_color: vec3,
             fresnel0: float) -> vec4:
    n = normalize(v_normal)
    view = normalize(v_world - eye_pos)
    mirrored = reflect(view, n)
    cos_theta = max(dot(-view, n), 0.0)
    k = fresnel0 + (1.0 - fresnel0) * pow(1.0 - cos_theta, 5.0)
    return vec4(mix(base_color, texture(environment, mirrored).rgb, k), 1.0)
