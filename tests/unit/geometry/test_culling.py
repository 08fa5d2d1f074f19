"""Facing and culling: the rasterizer's signed area, and Mesa's draw-module cull stage."""
from pipeline.geometry import culling
from pipeline.raster import rasterizer


def test_ccw_has_negative_area_and_is_front_by_default():
    area = rasterizer.signed_area(0, 0, 256, 0, 0, 256)  # counter-clockwise with y up
    assert area < 0
    assert culling.is_front_facing(area, True) and not culling.is_front_facing(area, False)
    assert culling.is_culled(False, culling.CULL_BACK) and not culling.is_culled(True, culling.CULL_BACK)
    assert culling.is_culled(True, culling.CULL_FRONT_AND_BACK) and not culling.is_culled(True, culling.CULL_NONE)


def test_draw_stage_cull_counts_zero_determinant_as_back_facing():
    # draw_pipe_cull.c: a zero float determinant is culled only when back faces are
    collinear = (0.0, 0.0, 1.0, 1.0, 2.0, 2.0)
    assert culling.draw_stage_culls(*collinear, culling.CULL_BACK, True)
    assert not culling.draw_stage_culls(*collinear, culling.CULL_FRONT, True)
    ccw = (0.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    assert culling.draw_stage_culls(*ccw, culling.CULL_FRONT, True)
    assert not culling.draw_stage_culls(*ccw, culling.CULL_BACK, True)
