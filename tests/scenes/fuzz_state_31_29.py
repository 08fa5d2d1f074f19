"""Minimal case found by `python -m pipeline fuzz-states` (case 29 of seed 31): colour 2xf2.
8x27 2 samples, 2xf2 renderbuffer; 1 draw(s), 3 vertices; clear, samples=2.
attachment 0 (2xf2): 216 pixel(s), first (0, 0): emulator (0.5, -0.0), OpenGL (0.5, 0.0)
The image `python -m pipeline compare` shows is the attachment 0 (2xf2) buffer's bytes as fbo.read gives them (NaNs made
one NaN), each pixel's bytes padded with 255 to whole RGBA pixels side by side."""
import sys

from pipeline.tools.state_fuzz import Case, render_scene

from pipeline.glsl import *


def vertex(in_pos: vec4, in_color: vec4) -> {"v_color": vec4, "v_flat": flat(vec4)}:
    return in_pos, in_color, in_color


def fragment(v_color: vec4, v_flat: vec4, *, scale: vec4, use_flat: int) -> {"out0": vec2}:
    f = (v_flat if use_flat == 1 else v_color) * scale
    return f.xy

SIZE = (8, 27)
CASE = Case.from_json('{"size": [8, 27], "attachments": [{"dtype": "f2", "components": 2, "texture": false, "output": 2}], "depth": false, "draws": [{"vertices": [[-1.6997615098953247, -2.262648344039917, -1.6271306276321411, 1.485613465309143, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [-0.10086362063884735, 0.3775395154953003, -1.0678622722625732, -0.8953571915626526, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [-0.05051368847489357, -1.3361194133758545, 1.3719817399978638, 1.1620211601257324, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]], "mode": "triangles", "indices": null, "scale": [1.0, 1.0, 1.0, 1.0], "use_flat": false, "ioffset": [0, 0, 0, 0], "uoffset": [0, 0, 0, 0], "blend": null, "blend_equation": ["FUNC_ADD"], "depth_test": false, "depth_func": "<", "depth_mask": true, "cull_face": null, "front_face": "ccw", "color_mask": null, "scissor": null, "polygon_offset": [0.0, 0.0], "provoking_vertex": "last", "depth_clamp_range": null, "viewport": null, "clear": [0.5, -1e-08, 0.5, 0.5, 0.19267958687325326], "clear_viewport": null, "point_size": 1.0, "line_width": 1.0, "wireframe": false, "multisample": true}], "background": [0.0, 0.0, 0.0, 0.0, 1.0], "samples": 2}')
SHOW = 0   # the buffer the image shows: a colour attachment's index, or -1 for the depth


def render(ctx):
    return render_scene(ctx, CASE, sys.modules[__name__], SHOW)
