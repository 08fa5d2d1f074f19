"""Perspective divide and viewport transform: clip coordinates to window coordinates (x, y, z, 1/w).

llvmpipe computes these in two places with different rounding, and we mirror both (see
shared/reference/llvmpipe-22.3.md): vertices straight from the vertex shader get the JIT's
`fma(x * (1/w), scale, translate)`, vertices made by the clipper get C's `x * oow * scale + translate`,
every step rounded to float32 (draw_pipe_clip.c interp). The vertex stage and the clipper call the
per-vertex functions as they make the vertices.
"""
from functools import lru_cache

import numpy as np
from ..kernels.jit import kernel

from ..shading.llvmpipe_math import fused_multiply_add as fma


MAX_VIEWPORT_SIZE = 16384         # llvmpipe's limit (PIPE_CAP / main/viewport.c clamp_viewport)
VIEWPORT_BOUNDS = (-32768, 32767)


def clamp_viewport(viewport):
    """glViewport's clamping (main/viewport.c): size to [0, 16384], origin to [-32768, 32767]."""
    x, y, width, height = viewport
    low, high = VIEWPORT_BOUNDS
    return (min(max(x, low), high), min(max(y, low), high),
            min(max(width, 0), MAX_VIEWPORT_SIZE), min(max(height, 0), MAX_VIEWPORT_SIZE))


@lru_cache(maxsize=64)
def viewport_transform_constants(viewport, depth_range=(0.0, 1.0)):
    """(scale, translate) float32 triples for a viewport (x, y, width, height), clamped as glViewport
    clamps it, as st_atom_viewport.c computes them in float: scale = width * 0.5, translate = x + width * 0.5."""
    x, y, width, height = (np.float32(v) for v in clamp_viewport(viewport))
    near, far = (np.float32(v) for v in depth_range)
    half = np.float32(0.5)
    scale = np.array([width * half, height * half, (far - near) * half], np.float32)
    translate = np.array([x + width * half, y + height * half, (near + far) * half], np.float32)
    return scale, translate


@kernel
def window_of_shaded_vertex(window, v, x, y, z, w, scale, translate):
    """window[v] for a vertex from the vertex shader: the draw JIT's fma(x * (1/w), scale, translate)."""
    oow = np.float32(1.0) / w
    window[v, 0] = fma(x * oow, scale[0], translate[0])
    window[v, 1] = fma(y * oow, scale[1], translate[1])
    window[v, 2] = fma(z * oow, scale[2], translate[2])
    window[v, 3] = oow


@kernel
def window_of_clipped_vertex(window, v, x, y, z, w, scale, translate):
    """window[v] for a vertex the clipper made: C's x * oow * scale + translate, each step rounded."""
    oow = np.float32(1.0) / w
    window[v, 0] = x * oow * scale[0] + translate[0]
    window[v, 1] = y * oow * scale[1] + translate[1]
    window[v, 2] = z * oow * scale[2] + translate[2]
    window[v, 3] = oow


@kernel
def to_window(positions, made_by_clipper, scale, translate):
    """(V, 4) window coordinates (x, y, z, 1/w_clip) of clip positions, each computed as its maker does."""
    window = np.empty((positions.shape[0], 4), np.float32)
    for v in range(positions.shape[0]):
        x, y, z, w = positions[v, 0], positions[v, 1], positions[v, 2], positions[v, 3]
        if made_by_clipper[v]:
            window_of_clipped_vertex(window, v, x, y, z, w, scale, translate)
        else:
            window_of_shaded_vertex(window, v, x, y, z, w, scale, translate)
    return window
