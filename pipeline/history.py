"""Pixel history: every fragment that reached a watched pixel, in draw order, with what became of it.

`pipeline.create_context(history=[(x, y), ...])` draws with the fragment loop's history variant (a kernel
variant chosen when the program's loop is made: drawing without history runs no recording code at all). The
variant records, for each fragment of a watched pixel, the fields of kernels/history.py's RECORD, its colour
outputs and the varyings it received; `ctx.pixel_history(x, y)` returns them as dicts:

    {"draw": 0, "primitive": 3, "instance": 0, "depth": 0.25, "depth_test": "passed" | "failed" | "off",
     "discarded": False, "color": [r, g, b, a], "inputs": {"v_color": [...]}, "vertices": [[x, y, z, 1/w] * 3],
     "framebuffer": the Framebuffer drawn into}

`draw` counts the context's render() calls from 0, `primitive` is the primitive's index in its draw (gl_PrimitiveID,
from 0 again in each instance), `color` the shader's first output before the output merger (every output in
"outputs"; None, and no outputs, for a fragment the shader discarded), `vertices` the primitive's window coordinates as rasterized (a clipped triangle's, a point's three
times, a line's second end twice). Into a multisampled framebuffer, "samples" gives the masks of the pixel's
samples covered and through the depth test."""
import numpy as np

from .api.errors import Error
from .kernels.history import DEPTH_TEST_NAMES, FIELD, FIELDS, buffers, record_width
from .shading.types import component_type

FIRST_CAPACITY = 16   # records per watched pixel and batch at first; a batch that needs more is drawn again
FIRST_RECORDS_SIZE = 1 << 21   # floats: with many watched pixels, fewer records each at first


class PixelHistory:
    """The watched pixels of a context and the fragments recorded for them."""

    def __init__(self, pixels):
        try:
            self.pixels = [(int(x), int(y)) for x, y in pixels]
        except (TypeError, ValueError):
            raise Error(f"create_context: history must be a list of (x, y) pixels, not {pixels!r}") from None
        if len(set(self.pixels)) != len(self.pixels):
            raise Error(f"create_context: history names a pixel twice ({self.pixels})")
        self.fragments = {pixel: [] for pixel in self.pixels}
        self.draws = 0          # render() calls so far

    def next_draw(self, program, framebuffer):
        """The DrawRecording of the context's next render() call."""
        recording = DrawRecording(self, self.draws, program, framebuffer)
        self.draws += 1
        return recording

    def of(self, x, y, framebuffer=None):
        """The fragments recorded at (x, y), in draw order; with `framebuffer`, those drawn into it only."""
        if (x, y) not in self.fragments:
            raise Error(f"pixel_history: pixel ({x}, {y}) is not watched; the context watches "
                        f"{', '.join(map(str, self.pixels)) or 'none'} (create_context(history=[(x, y), ...]))")
        return [dict(f) for f in self.fragments[(x, y)] if framebuffer is None or f["framebuffer"] is framebuffer]


class DrawRecording:
    """One draw's recording: the arrays the loop records in, and what its records mean."""

    def __init__(self, history, draw, program, framebuffer):
        self.history, self.draw, self.program, self.framebuffer = history, draw, program, framebuffer
        self.multisampled = bool(framebuffer.samples)
        self.n_outputs = len(program.fragment.colours)
        self.width = record_width(self.n_outputs, program.varying_width)
        self.capacity = max(2, min(FIRST_CAPACITY, FIRST_RECORDS_SIZE // (len(history.pixels) * self.width or 1)))

    def buffers(self, primitive_ids):
        """The arrays for one batch (kernels.interface's history parameters)."""
        return _Buffers(*buffers(self.history.pixels, self.framebuffer.size, self.capacity, self.width), primitive_ids)

    def collect(self, batch_buffers):
        """Take a batch's records; False, with the capacity raised, if some pixel had more than there was room
        for (the batch must then be drawn again)."""
        most = int(batch_buffers.counts.max(initial=0))
        if most > self.capacity:
            self.capacity = most
            return False
        for h in np.flatnonzero(batch_buffers.counts):
            pixel = self.history.pixels[h]
            for row in batch_buffers.records[h, :batch_buffers.counts[h]]:
                self.history.fragments[pixel].append(self._fragment(row))
        return True

    def _fragment(self, row):
        def field(name):
            return row[FIELD[name]]

        outputs = row[len(FIELDS):len(FIELDS) + 4 * self.n_outputs].reshape(-1, 4)
        outputs = [[_typed(value, component_type(v.type)) for value in values]
                   for values, v in zip(outputs, self.program.fragment.colours)]
        fragment = {
            "draw": self.draw,
            "primitive": int(field("primitive")),
            "instance": int(field("instance")),
            "depth": float(field("depth")),
            "depth_test": DEPTH_TEST_NAMES[int(field("depth_test"))],
            "discarded": bool(field("discarded")),
            "color": outputs[0] if outputs and not field("discarded") else None,
            "outputs": outputs if not field("discarded") else [],
            "inputs": self._inputs(row[len(FIELDS) + 4 * self.n_outputs:]),
            "vertices": [[float(field(f"vertex{v}_{c}")) for c in "xyzw"] for v in range(3)],
            "framebuffer": self.framebuffer,
        }
        if self.multisampled:
            fragment["samples"] = {"covered": _sample_list(field("covered_samples")),
                                   "passed": _sample_list(field("passed_samples"))}
        return fragment

    def _inputs(self, components):
        """Each varying's components as the fragment received them (an integer's from its bits)."""
        inputs = {}
        for v in self.program.varyings:
            offset = self.program.varying_offsets[v.name]
            values = np.float32(components[offset:offset + v.size])
            kind = component_type(v.type)
            if kind in ("int", "uint"):
                values = values.view(np.int32 if kind == "int" else np.uint32)
            inputs[v.name] = [_typed(value, kind) for value in values]
        return inputs


class _Buffers:
    def __init__(self, index, records, counts, primitive_ids):
        self.index, self.records, self.counts, self.primitive_ids = index, records, counts, primitive_ids


def _typed(value, kind):
    return float(value) if kind == "float" else int(value) if kind in ("int", "uint") else bool(value)


def _sample_list(mask):
    mask = int(mask)
    return [s for s in range(4) if mask >> s & 1]
