"""A soft round particle for alpha blending (ctx.blend_func = DEFAULT_BLENDING): each quad's corners carry a uv
from -1 to 1, and the colour's alpha falls off as (1 - r^2)^2 from the centre to the rim. Twin of
glsl_reference/particle.vert and .frag."""
from pipeline.glsl import *


def vertex(in_pos: vec2, in_uv: vec2, in_color: vec4) -> {"v_uv": vec2, "v_color": vec4}:
    return vec4(in_pos, 0.0, 1.0), in_uv, in_color


def fragment(v_uv: vec2, v_color: vec4) -> vec4:
    falloff = clamp(1.0 - dot(v_uv, v_uv), 0.0, 1.0)
    return vec4(v_color.rgb, v_color.a * falloff * falloff)
