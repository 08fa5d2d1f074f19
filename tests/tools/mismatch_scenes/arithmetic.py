"""Differs in the fragment shader's arithmetic only: the Python side halves the red channel."""
from pipeline.glsl import *

from _differing import FRAGMENT_GLSL, SIZE, VERTEX_GLSL, draw_quad, framebuffer, pair, vertex


def fragment(v_shade: float) -> vec4:
    return vec4(v_shade * 0.5, 0.25, 0.75, 1.0)


def render(ctx):
    fbo = framebuffer(ctx)
    draw_quad(ctx, pair(ctx, vertex, fragment, VERTEX_GLSL, FRAGMENT_GLSL))
    return fbo
