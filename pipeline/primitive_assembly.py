"""Primitive assembly: turn a draw's vertex sequence into triangles, as index triples into the shaded
vertices. The vertex order of every triangle is llvmpipe's (lp_setup_vbuf.c, last-vertex provoking), which
matters for exactness: setup builds its plane equations from v0, v1, v2 in this order."""
import numpy as np

POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 0, 1, 2, 3, 4, 5, 6
TRIANGLE_MODES = (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)


def triangle_order(mode: int, count: int) -> np.ndarray:
    """(T, 3) positions in the vertex sequence 0..count-1 of each triangle, for one instance."""
    if mode == TRIANGLES:
        return np.arange(count - count % 3, dtype=np.int64).reshape(-1, 3)
    k = np.arange(max(count - 2, 0), dtype=np.int64)
    if mode == TRIANGLE_STRIP:
        odd = k & 1  # odd triangles swap their first two vertices, keeping the last one provoking
        return np.stack([k + odd, k + 1 - odd, k + 2], axis=1)
    if mode == TRIANGLE_FAN:
        return np.stack([np.zeros_like(k), k + 1, k + 2], axis=1)
    raise ValueError(f"primitive mode {mode} is not a triangle mode (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)")


def assemble(mode: int, count: int, instances: int, shaded_per_instance: int, slots: np.ndarray) -> np.ndarray:
    """Triangles of all instances, in draw order, as int32 indices into the shaded-vertex arrays.

    `slots[i]` is the shaded vertex (within one instance) of position i of the vertex sequence; the vertex
    stage shades `shaded_per_instance` vertices per instance, instance after instance.
    """
    per_instance = slots[triangle_order(mode, count)]
    offsets = (np.arange(instances, dtype=np.int64) * shaded_per_instance)[:, None, None]
    return (per_instance[None] + offsets).reshape(-1, 3).astype(np.int32)
