"""Face culling, decided from the snapped fixed-point signed area as llvmpipe does (lp_setup_tri.c).

The area is dx01*dy20 - dx20*dy01 of the snapped window coordinates; with GL's y-up window coordinates
(an FBO: no flip), a counter-clockwise triangle has a negative area.
"""
from ..kernels.jit import kernel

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


@kernel
def draw_stage_culls(x0, y0, x1, y1, x2, y2, cull_mode, front_is_ccw):
    """The draw module's cull stage (draw_pipe_cull.c), which triangles of a segment that needed clipping
    pass before setup: the sign of a float32 determinant of the window positions, zero counting as back
    facing. It can disagree with the snapped area on nearly degenerate triangles."""
    det = (x0 - x2) * (y1 - y2) - (y0 - y2) * (x1 - x2)
    return is_culled(det != 0 and (det > 0) == front_is_ccw, cull_mode)
