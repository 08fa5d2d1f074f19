"""Fuzzer regression (seed 400, case 1888): a degenerate clipped triangle whose depth plane is infinite;
the NaN depth becomes 1.0 in llvmpipe's clamp (x86 minps), so it passes a ">=" test against a cleared buffer."""
from pipeline.tools.fuzz import Case, render_case

SIZE = (33, 19)
BACKGROUND = (0, 0, 0, 0)
CASE = Case.from_json('{"size": [33, 19], "draws": [{"vertices": [[0.7878788113594055, -0.21052631735801697, -1.3617018461227417, 1.0, 0.5554449558258057, 0.5009204745292664, 1.015349268913269], [-0.4848484992980957, 0.9473684430122375, -0.7119368314743042, 1.0, -0.18852244317531586, 0.9265510439872742, 0.6045481562614441], [-0.3636363744735718, -0.5263158082962036, 1.455052137374878, 1.0, 0.3099953830242157, 0.31203219294548035, 0.15692806243896484]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": null, "front_face": "ccw", "depth_test": false, "depth_func": "<", "depth_mask": true, "viewport": null, "clear": null}, {"vertices": [[-0.42424243688583374, 0.42105263471603394, 1.4457876682281494, 1.0, 0.8793033361434937, 0.18998205661773682, 0.54099041223526], [-0.9090909361839294, 0.7368420958518982, -0.20295751094818115, 1.0, 0.29329732060432434, 0.9357897043228149, 0.09850787371397018], [0.5454545617103577, -0.21052631735801697, -0.07446971535682678, 1.0, 1.1621828079223633, 0.1454707384109497, 1.057607889175415]], "mode": "triangles", "indices": null, "interpolation": "smooth", "cull_face": null, "front_face": "cw", "depth_test": true, "depth_func": ">=", "depth_mask": true, "viewport": null, "clear": null}]}')


def render(ctx):
    return render_case(ctx, CASE)
