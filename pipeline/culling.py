"""Face culling, decided from the snapped fixed-point signed area as llvmpipe does (lp_setup_tri.c).

The area is dx01*dy20 - dx20*dy01 of the snapped window coordinates; with GL's y-up window coordinates
(an FBO: no flip), a counter-clockwise triangle has a negative area.
"""
from .jit import kernel

CULL_NONE, CULL_FRONT, CULL_BACK, CULL_FRONT_AND_BACK = 0, 1, 2, 3


@kernel
def is_front_facing(area, front_is_ccw):
    return (area < 0) == front_is_ccw


@kernel
def is_culled(front_facing, cull_mode):
    if cull_mode == CULL_NONE:
        return False
    if cull_mode == CULL_FRONT_AND_BACK:
        return True
    return front_facing == (cull_mode == CULL_FRONT)
