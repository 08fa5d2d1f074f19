"""Fuzzer regression (seed 100, case 4580): a nearly degenerate triangle crossing the near plane with
culling on; Mesa's draw-module cull stage drops it on the sign of a float determinant (draw_pipe_cull.c)."""
from pipeline.tools.fuzz import Case, render_case

SIZE = (32, 23)
BACKGROUND = (0, 0, 0, 0)
CASE = Case.from_json('{"size": [32, 23], "draws": [{"vertices": [[-3.370171546936035, -0.4519951641559601, -0.7368696928024292, 2.128070116043091, 0.2305692732334137, 0.24982604384422302, 0.2574368417263031], [-2.705543279647827, 1.189677119255066, -1.7264189720153809, 2.976604700088501, 1.1518912315368652, 0.34122905135154724, 1.0924164056777954], [2.480025053024292, -1.157508373260498, 2.038590431213379, 2.1957972049713135, 0.5423060655593872, 0.1539529711008072, 0.4000351130962372]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": null, "front_face": "cw", "depth_test": false, "depth_func": "<", "depth_mask": true, "viewport": null, "clear": null}, {"vertices": [[0.59375, -0.260869562625885, -0.8936758637428284, 1.0, 0.8453328013420105, 0.44416558742523193, 0.4008013606071472], [0.40625, -0.3478260934352875, 0.6590073704719543, 1.0, 0.44285595417022705, 0.18402691185474396, 0.09596583247184753], [0.21875, -0.43478259444236755, -1.3026193380355835, 1.0, 0.1967604011297226, 0.30113378167152405, 0.034707535058259964]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": "front", "front_face": "cw", "depth_test": false, "depth_func": "<", "depth_mask": true, "viewport": null, "clear": null}]}')


def render(ctx):
    return render_case(ctx, CASE)
