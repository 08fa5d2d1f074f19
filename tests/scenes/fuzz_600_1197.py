"""Fuzzer regression (seed 600, case 1197): a clipped sliver whose float determinant is exactly zero;
Mesa's draw cull stage counts that as back facing, so with front culling it is drawn."""
from pipeline.tools.fuzz import Case, render_case

SIZE = (19, 44)
BACKGROUND = (0, 0, 0, 0)
CASE = Case.from_json('{"size": [19, 44], "draws": [{"vertices": [[0.0, -0.7954545617103577, -1.0146081447601318, 1.0, 0.2799440622329712, 0.2839283347129822, 0.09484612941741943], [-0.6315789222717285, -0.8863636255264282, 1.0340895652770996, 1.0, 1.031994342803955, 0.5459738373756409, -0.01763959974050522], [-0.6315789222717285, -0.8863636255264282, -0.45897382497787476, 1.0, 1.0482571125030518, 1.0240205526351929, 0.319478303194046]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": "front", "front_face": "cw", "depth_test": false, "depth_func": "<", "depth_mask": true, "viewport": null, "clear": null}]}')


def render(ctx):
    return render_case(ctx, CASE)
