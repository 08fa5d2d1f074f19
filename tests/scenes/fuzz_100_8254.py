"""Fuzzer regression (seed 100, case 8254): a nearly degenerate triangle crossing the near plane with
culling on; Mesa's draw-module cull stage drops it on the sign of a float determinant (draw_pipe_cull.c)."""
from pipeline.tools.fuzz import Case, render_case

SIZE = (12, 34)
BACKGROUND = (0, 0, 0, 0)
CASE = Case.from_json('{"size": [12, 34], "draws": [{"vertices": [[-0.4166666567325592, -0.20588235557079315, -0.8713587522506714, 1.0, 1.1949901580810547, 0.7490205764770508, 0.9876495003700256], [-0.9166666865348816, -0.7352941036224365, -0.7404659390449524, 1.0, 0.23710866272449493, 1.0199826955795288, -0.1378265768289566], [0.4166666567325592, 0.6764705777168274, -1.1906459331512451, 1.0, 0.39607492089271545, 0.4233725965023041, 0.9118207693099976]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": "front", "front_face": "cw", "depth_test": false, "depth_func": "<", "depth_mask": true, "viewport": null, "clear": null}]}')


def render(ctx):
    return render_case(ctx, CASE)
