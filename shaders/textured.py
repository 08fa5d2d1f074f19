"""Texture mapping: the twin of glsl_reference/textured.vert and textured.frag.

Vertex: the position to clip space (mvp); the texture coordinates passed on, interpolated perspective-
correct (GL's default, smooth), scaled and offset by uv_transform (xy: scale, zw: offset).
Fragment: the texture looked up at them (its filter, wrap modes and mipmaps decide how: magnified texels
blend with LINEAR or stay blocks with NEAREST; a receding plane minifies, and mipmaps choose the level from
the 2x2 quad's derivatives), times a tint.
"""
from pipeline.glsl import *


def vertex(in_pos: vec3, in_uv: vec2, *, mvp: mat4, uv_transform: vec4) -> {"v_uv": vec2}:
    return mvp * vec4(in_pos, 1.0), in_uv * uv_transform.xy + uv_transform.zw


def fragment(v_uv: vec2, *, tex: sampler2D, tint: vec4) -> vec4:
    return texture(tex, v_uv) * tint
