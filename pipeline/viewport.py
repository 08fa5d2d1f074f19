"""Perspective divide and viewport transform: clip coordinates to window coordinates (x, y, z, 1/w).

llvmpipe computes these in two places with different rounding, and we mirror both (see
shared/reference/llvmpipe-22.3.md): vertices straight from the vertex shader get the JIT's
`fma(x * (1/w), scale, translate)`, vertices made by the clipper get C's `x * oow * scale + translate`,
every step rounded to float32 (draw_pipe_clip.c interp).
"""
from functools import lru_cache

import numpy as np
from .jit import kernel

from .glsl import fused_multiply_add as fma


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
    """(scale, translate) float32 triples for a viewport (x, y, width, height), as st_atom_viewport.c
    computes them in float: scale = width * 0.5, translate = x + width * 0.5."""
    x, y, width, height = (np.float32(v) for v in viewport)
    near, far = (np.float32(v) for v in depth_range)
    half = np.float32(0.5)
    scale = np.array([width * half, height * half, (far - near) * half], np.float32)
    translate = np.array([x + width * half, y + height * half, (near + far) * half], np.float32)
    return scale, translate


@kernel
def to_window(positions, computed_in_c, scale, translate):
    """(V, 4) window coordinates: x, y, z and 1/w_clip."""
    n = positions.shape[0]
    window = np.empty((n, 4), np.float32)
    one = np.float32(1.0)
    for v in range(n):
        oow = one / positions[v, 3]
        for c in range(3):
            if computed_in_c[v]:
                window[v, c] = positions[v, c] * oow * scale[c] + translate[c]
            else:
                window[v, c] = fma(positions[v, c] * oow, scale[c], translate[c])
        window[v, 3] = oow
    return window
