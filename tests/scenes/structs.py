"""Structs (`@struct`): nested (a Light holds a Material), built with an int converted for a float member,
passed to and returned from helpers, written member by member (`light.material.shine = ...`,
`lights[1].pos.x = ...`), in an array of structs read in a loop. One Python source: OpenGL draws its
translation."""
import numpy as np
from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer


@struct
class Material:
    albedo: vec3
    shine: float


@struct
class Light:
    pos: vec3
    colour: vec3
    material: Material


def vertex(in_pos: vec2, in_normal: vec3) -> {"v_normal": vec3, "v_world": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_normal, vec3(in_pos, 0.0)


def shade(light: Light, n: vec3, p: vec3) -> vec3:
    l = normalize(light.pos - p)
    return light.colour * light.material.albedo * pow(max(dot(n, l), 0.0), light.material.shine)


def brighter(light: Light) -> Light:
    light.colour *= 1.5
    light.material.shine = light.material.shine * 0.5
    return light


def fragment(v_normal: vec3, v_world: vec3) -> vec4:
    n = normalize(v_normal)
    key = Light(vec3(-1.0, 0.5, 1.5), vec3(0.9, 0.3, 0.2), Material(vec3(0.8), 4))
    fill = brighter(Light(vec3(1.2, -0.3, 1.0), vec3(0.2, 0.6, 0.3), Material(vec3(0.5, 0.7, 1.0), 2.0)))
    lights = array(Light, 2)(key, fill)
    total = vec3(0.0)
    for i in range(2):
        total += shade(lights[i], n, v_world)
    lights[1].pos.x = 0.25
    return vec4(total * 0.5 + lights[1].pos * 0.1, 1.0)


def render(ctx):
    fbo = framebuffer(ctx, (48, 32))
    rows = np.array([(-1, -1, -0.4, -0.3, 0.9), (1, -1, 0.5, -0.2, 0.8), (1, 1, 0.3, 0.6, 0.7),
                     (-1, 1, -0.5, 0.4, 0.75)], "f4")[[0, 1, 2, 0, 2, 3]]
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 3f", "in_pos", "in_normal")]).render()
    return fbo
