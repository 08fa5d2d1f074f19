"""Shaders that must fail to compile, each with a known line (the tests read the line numbers)."""
from pipeline.glsl import *


def vertex(in_pos: vec3, *, mvp: mat4) -> {"v_color": vec3}:
    return mvp * vec4(in_pos, 1.0), in_pos


def fragment_adds_vec3_to_vec4(v_color: vec3) -> vec4:
    mixed = v_color + vec4(1.0)  # line 10: sizes differ
    return vec4(mixed.xyz, 1.0)


def fragment_unknown_swizzle(v_color: vec3) -> vec4:
    return vec4(v_color.xyq, 1.0)  # line 15: no such component


def fragment_reads_unknown_varying(v_normal: vec3) -> vec4:
    return vec4(v_normal, 1.0)


def fragment_without_annotation(v_color) -> vec4:
    return vec4(v_color, 1.0)


def fragment_imports_math(v_color: vec3) -> vec4:
    import math  # line 27: not in the dialect
    return vec4(v_color, 1.0)


def fragment_reads_undefined_name(v_color: vec3) -> vec4:
    return vec4(v_color * undefined_name, 1.0)  # line 32: defined nowhere


def halve(x: float, n: int) -> float:
    return x if n <= 0 else halve(x * 0.5, n - 1)  # line 36: calls itself (GLSL forbids recursion)


def ping(x: float, n: int) -> float:
    return x if n <= 0 else pong(x * 0.5, n - 1)


def pong(x: float, n: int) -> float:
    return x if n <= 0 else ping(x * 0.5, n - 1)  # line 44: closes the cycle


def fragment_calls_recursive_helper(v_color: vec3) -> vec4:
    return vec4(v_color * halve(1.0, 1), 1.0)


def fragment_calls_mutually_recursive_helpers(v_color: vec3) -> vec4:
    return vec4(v_color * ping(1.0, 1), 1.0)


def fragment_reads_sample_id(v_color: vec3, gl_SampleID: int) -> vec4:
    return vec4(v_color, float(gl_SampleID))
