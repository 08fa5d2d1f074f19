"""The fixed-function state of a draw, in one place. SwiftShader's rule (PixelProcessor::State): a field
whose value needs different kernel code is part of the compiled kernel's key, and is marked so here; every
other field is a run-time argument of the stage loops (kernels.interface passes them from this object).
Every field here but multisampling is a run-time argument (blending too: its factors are data); with it, the
colour attachments' formats (fragment/render_targets.py) and the primitive are the fragment loop's key."""
from dataclasses import dataclass, field, fields

import numpy as np


def run_time():
    """A field passed to the kernels as an argument: changing it needs no new code."""
    return field(metadata={"kernel_key": False})


def specialized():
    """A field the kernels are specialized on: each value has its own compiled loop."""
    return field(metadata={"kernel_key": True})


@dataclass(frozen=True)
class PipelineState:
    viewport: tuple = run_time()            # (x, y, width, height), before glViewport's clamping
    depth_range: tuple = run_time()         # glDepthRange's (near, far), float32 in [0, 1]
    depth_bounds: tuple = run_time()        # the depth clamp's float32 [low, high]: (0, 1) without it
    clip_planes: int = run_time()           # the outcode bits clipped against: no near and far under depth clamp
    first_provoking: bool = run_time()      # FIRST_VERTEX_CONVENTION: vertex order, flat varyings, clipper fans
    cull_mode: int = run_time()             # geometry.culling.CULL_*
    front_is_ccw: bool = run_time()
    depth_test: bool = run_time()           # enabled and a depth attachment exists
    depth_function: int = run_time()        # fragment.depth_test codes (GL's bit patterns)
    depth_write: bool = run_time()
    polygon_offset: bool = run_time()       # add the offset slot to z (filled triangles: moderngl's non-zero
                                            # ctx.polygon_offset; lines: always, the slot 0)
    offset_units: np.float32 = run_time()   # raster.interpolation.depth_offset_units of the units
    offset_factor: np.float32 = run_time()
    scissor: np.ndarray = run_time()        # the pixels that may be written: (x0, y0, x1, y1), ends excluded
    point_size: np.float32 = run_time()     # the size of points (raster.points), unless per_vertex_point_size
    per_vertex_point_size: bool = run_time()  # PROGRAM_POINT_SIZE, and the vertex shader writes gl_PointSize
    line_width: int = run_time()            # raster.lines.fixed_line_width of ctx.line_width
    wireframe: bool = run_time()            # ctx.wireframe, in a draw of triangles: their edges as lines
    wireframe_offset: bool = run_time()     # the polygon offset, applied to a wireframe's vertices
    color_write_masks: np.ndarray = run_time()  # per colour attachment, output_merge.write_mask of its colour mask
    blending: bool = run_time()             # BLEND enabled (and a colour attachment to blend into)
    blend_state: np.ndarray = run_time()    # fragment.blending.blend_state: factors, equations, blend colour
    multisampling: int = specialized()      # raster.multisample: SINGLE (1x), PER_SAMPLE, PIXEL_ON_SAMPLES

    def kernel_key(self):
        """The values of the fields the compiled kernels are specialized on."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.metadata["kernel_key"])
