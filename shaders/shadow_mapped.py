"""Shadow mapping with a depth texture: the twin of glsl_reference/shadow_mapped.vert and shadow_mapped.frag.

The classic two passes. First the scene is drawn from the light into a depth texture (the `depth_only`
shader; a framebuffer with only a depth attachment): each texel holds the nearest depth the light sees. Then, drawn from
the camera, each fragment's position in the light's view (light_mvp, with the bias matrix that takes clip
space to [0, 1]) is compared with the map: a sampler2DShadow lookup returns the fraction of its taps where
the fragment is no farther than the map's depth ('<=', LINEAR: the four nearest texels weighed). Four such
lookups one texel apart (textureProjOffset) are averaged: percentage-closer filtering, for soft edges.
Lighting: one directional light, Lambert diffuse scaled by that visibility, plus ambient; a depth bias
(depth_bias, in the light's depth units) keeps lit surfaces from shadowing themselves ("shadow acne").
"""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_normal: vec3, in_color: vec3, *, mvp: mat4, light_texture_mvp: mat4
           ) -> {"v_normal": vec3, "v_color": vec3, "v_light": vec4}:
    return mvp * vec4(in_pos, 1.0), in_normal, in_color, light_texture_mvp * vec4(in_pos, 1.0)


def fragment(v_normal: vec3, v_color: vec3, v_light: vec4, *, shadow_map: sampler2DShadow, light_dir: vec3,
             depth_bias: float, ambient: float) -> vec4:
    where = v_light - vec4(0.0, 0.0, depth_bias * v_light.w, 0.0)
    visible = 0.25 * (textureProjOffset(shadow_map, where, ivec2(-1, -1)) +
                      textureProjOffset(shadow_map, where, ivec2(1, -1)) +
                      textureProjOffset(shadow_map, where, ivec2(-1, 1)) +
                      textureProjOffset(shadow_map, where, ivec2(1, 1)))
    diffuse = max(dot(normalize(v_normal), normalize(light_dir)), 0.0)
    return vec4(v_color * (ambient + (1.0 - ambient) * diffuse * visible), 1.0)
