"""Pixel history's kernel side: the record the fragment loop's history variant writes for each fragment that
reaches a watched pixel, declared once here (the loop's statements and pipeline/history.py's reader both come
from RECORD), and the lookup of a fragment's pixel among the watched ones.

A record is one float64 row (every field a float32, int32 or uint32 value, so exact): the fixed fields of
RECORD, then each colour output's four components, then every varying component the fragment received (an
integer varying's bits, as the loop carries them). The records of watched pixel h are records[h, :count[h]]:
each pixel's band belongs to one thread, so a pixel's records are written by one thread, in draw order."""
import numpy as np
from numba import njit

# (field, the loop's expression for it). The names the expressions use are set by fragment_loop's history
# statements: `covered` and `passed` are the pixel's samples (bit s: sample s; bit 0 alone at 1x) covered by
# the primitive and through the depth test; `depth_status` DEPTH_OFF, DEPTH_PASSED or DEPTH_FAILED.
RECORD = (
    ("primitive", "primitive_ids[t, 0]"),
    ("instance", "primitive_ids[t, 1]"),
    ("depth", "{z}"),
    ("depth24", "{z24}"),
    ("depth_test", "{depth_status}"),
    ("discarded", "0 if {alive} else 1"),
    ("covered_samples", "{covered}"),
    ("passed_samples", "{passed}"),
    *((f"vertex{v}_{c}", f"window[i{v}, {k}]") for v in range(3) for k, c in enumerate("xyzw")),
)
FIELDS = tuple(name for name, _ in RECORD)
FIELD = {name: i for i, name in enumerate(FIELDS)}
DEPTH_OFF, DEPTH_PASSED, DEPTH_FAILED = 0, 1, 2
DEPTH_TEST_NAMES = {DEPTH_OFF: "off", DEPTH_PASSED: "passed", DEPTH_FAILED: "failed"}


def record_width(n_outputs, n_components):
    """A record's floats: the fixed fields, four per colour output, one per varying component."""
    return len(RECORD) + 4 * n_outputs + n_components


@njit(cache=True, nogil=True)
def watched_pixel(index, x, y):
    """The index of pixel (x, y) among the watched ones: `index` (H, W) holds it, or -1 where none is."""
    return index[y, x]


def record_statements(indent, x, y, outputs, n_outputs, components, **fields):
    """The loop's statements recording the fragment at (x, y) if it is watched: `outputs` the shader's result
    (its one output, or the tuple of them), `components` the names of the varying components' values, `fields`
    the names RECORD's expressions take (z, z24, depth_status, alive, covered, passed)."""
    pad = " " * indent
    values = [expression.format(**fields) for _, expression in RECORD]
    for j in range(n_outputs):
        output = outputs if n_outputs == 1 else f"{outputs}[{j}]"
        values += [f"{output}.{c}" for c in "xyzw"]
    values += list(components)
    lines = [f"{pad}watched = watched_pixel(history_index, {x}, {y})",
             f"{pad}if watched >= 0:",
             f"{pad}    n_recorded = history_counts[watched]",
             f"{pad}    history_counts[watched] = n_recorded + 1",
             f"{pad}    if n_recorded < history_records.shape[1]:"]
    lines += [f"{pad}        history_records[watched, n_recorded, {i}] = {value}" for i, value in enumerate(values)]
    return lines


def buffers(pixels, size, capacity, width):
    """The history variant's three arrays for watching `pixels` in a framebuffer of `size`: the index of each
    pixel (-1 where none is watched), the records, the counts."""
    index = np.full((size[1], size[0]), -1, np.int32)
    for h, (x, y) in enumerate(pixels):
        if 0 <= x < size[0] and 0 <= y < size[1]:
            index[y, x] = h
    return index, np.zeros((len(pixels), capacity, width), np.float64), np.zeros(len(pixels), np.int64)
