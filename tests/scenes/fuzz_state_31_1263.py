"""Minimal case found by `python -m pipeline fuzz-states` (case 1263 of seed 31): colour 4xf4.
3x2 2 samples, 4xf4 renderbuffer; 1 draw(s), 3 vertices; samples=2, scissor.
attachment 0 (4xf4): 1 pixel(s), first (1, 1): emulator (0.125, 0.125, 0.125, 0.125), OpenGL (0.0, 0.0, 0.0, 0.0)
The image `python -m pipeline compare` shows is the attachment 0 (4xf4) buffer's bytes as fbo.read gives them (NaNs made
one NaN), each pixel's bytes padded with 255 to whole RGBA pixels side by side."""
import sys

from pipeline.tools.state_fuzz import Case, render_scene

from pipeline.glsl import *


def vertex(in_pos: vec4, in_color: vec4) -> {"v_color": vec4, "v_flat": flat(vec4)}:
    return in_pos, in_color, in_color


def fragment(v_color: vec4, v_flat: vec4, *, scale: vec4, use_flat: int) -> {"out0": vec4}:
    f = (v_flat if use_flat == 1 else v_color) * scale
    return f.xyzw

SIZE = (3, 2)
CASE = Case.from_json('{"size": [3, 2], "attachments": [{"dtype": "f4", "components": 4, "texture": false, "output": 4}], "depth": false, "draws": [{"vertices": [[-1.4967646598815918, -1.0479718446731567, -0.6309410929679871, 1.1320781707763672, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [-2.2439146041870117, 1.6343200206756592, -0.02577030472457409, 1.7567307949066162, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [3.604465961456299, 1.93853759765625, 1.2802547216415405, 2.551116943359375, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]], "mode": "triangles", "indices": null, "scale": [1.0, 1.0, 1.0, 1.0], "use_flat": false, "ioffset": [0, 0, 0, 0], "uoffset": [0, 0, 0, 0], "blend": null, "blend_equation": ["FUNC_ADD"], "depth_test": false, "depth_func": "<", "depth_mask": true, "cull_face": null, "front_face": "ccw", "color_mask": null, "scissor": [2, -1, 0, 4], "polygon_offset": [0.0, 0.0], "provoking_vertex": "last", "depth_clamp_range": null, "viewport": null, "clear": null, "clear_viewport": null, "point_size": 1.0, "line_width": 1.0, "wireframe": false, "multisample": true}], "background": [0.0, 0.0, 0.0, 0.0, 1.0], "samples": 2}')
SHOW = 0   # the buffer the image shows: a colour attachment's index, or -1 for the depth


def render(ctx):
    return render_scene(ctx, CASE, sys.modules[__name__], SHOW)
