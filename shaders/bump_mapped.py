"""Bump mapping from a height map: the twin of glsl_reference/bump_mapped.vert and bump_mapped.frag.

The course's bump map: the partial derivatives of a height map perturb the normal, so lighting shows
detail the geometry does not have. Here the derivatives are the fragment stage's (dFdx, dFdy over the 2x2
quad) of the height looked up in the map and of the surface position, as in Mikkelsen's "Bump Mapping
Unparametrized Surfaces on the GPU" (2010): no tangents needed.
Vertex: the position to clip space (mvp) and to world space (model), the normal to world space
(normal_matrix), the texture coordinates scaled by uv_scale.
Fragment: h = bump_height * height(uv); sigma_s = dFdx(p), sigma_t = dFdy(p); r1 = sigma_t x n,
r2 = n x sigma_s, det = sigma_s . r1; the surface gradient sign(det) * (dFdx(h) r1 + dFdy(h) r2); the
perturbed normal normalize(|det| n - gradient); then one directional light, diffuse and Blinn-Phong
specular, on the colour the map's green and blue channels give.
"""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_normal: vec3, in_uv: vec2, *, mvp: mat4, model: mat4, normal_matrix: mat3,
           uv_scale: float) -> {"v_world": vec3, "v_normal": vec3, "v_uv": vec2}:
    return mvp * vec4(in_pos, 1.0), (model * vec4(in_pos, 1.0)).xyz, normal_matrix * in_normal, in_uv * uv_scale


def perturbed_normal(p: vec3, n: vec3, height: float) -> vec3:
    sigma_s = dFdx(p)
    sigma_t = dFdy(p)
    r1 = cross(sigma_t, n)
    r2 = cross(n, sigma_s)
    det = dot(sigma_s, r1)
    gradient = sign(det) * (dFdx(height) * r1 + dFdy(height) * r2)
    return normalize(abs(det) * n - gradient)


def fragment(v_world: vec3, v_normal: vec3, v_uv: vec2, *, heights: sampler2D, bump_height: float,
             light_dir: vec3, eye_pos: vec3, shininess: float) -> vec4:
    texel = texture(heights, v_uv)
    n = perturbed_normal(v_world, normalize(v_normal), bump_height * texel.r)
    l = normalize(light_dir)
    h = normalize(l + normalize(eye_pos - v_world))
    diffuse = max(dot(n, l), 0.0)
    specular = pow(max(dot(n, h), 0.0), shininess) if diffuse > 0.0 else 0.0
    colour = vec3(0.55, 0.35 + 0.4 * texel.g, 0.25 + 0.5 * texel.b)
    return vec4(clamp(colour * (0.15 + 0.85 * diffuse) + vec3(0.4 * specular), 0.0, 1.0), 1.0)
