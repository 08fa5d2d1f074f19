"""4x multisampling as llvmpipe rasterizes it (notes/llvmpipe-msaa.md sections 2-6, no mismatch): a 4x target
holds four samples per pixel, stored side by side (sample s of pixel x is column 4x + s of the loop's arrays).

With GL_MULTISAMPLE on (PER_SAMPLE) vertices snap without the half-pixel offset, so pixel corners lie on
multiples of 256; each sample is covered where the three edge functions are > 0 at its position (the 1x
rule, bias included, at other points); the shader runs once per pixel with a covered sample, at the pixel
centre; z is evaluated, depth-tested and written per sample, and the colour written or blended into each
sample covered and through the test. With it off on a 4x target (PIXEL_ON_SAMPLES) the 1x rasterizer runs,
colour goes to all four samples and the depth test reads and writes sample 0 only (lp_state_fs.c:893-899)."""
import numpy as np

from ..kernels.jit import kernel
from .rasterizer import FIXED_ONE, SUBPIXEL_BITS, row_span

SINGLE, PER_SAMPLE, PIXEL_ON_SAMPLES = 0, 1, 2   # the fragment loop's multisampling (a kernel key)
MULTISAMPLING_NAMES = {SINGLE: "none (1x)", PER_SAMPLE: "4x, per sample",
                       PIXEL_ON_SAMPLES: "4x target, GL_MULTISAMPLE off"}
SAMPLES = 4                                      # llvmpipe's only count beyond 1: samples 1, 2 and 4 give 4x

# lp_rast.c lp_sample_pos_4x, from the pixel's lower-left corner (GL's y up), in 1/256 pixel (lp_scene.c:
# util_iround(pos * 256)); as float32 offsets for z
SAMPLE_POSITIONS = ((96, 32), (224, 96), (32, 160), (160, 224))
SAMPLE_OFFSETS = tuple((np.float32(x / FIXED_ONE), np.float32(y / FIXED_ONE)) for x, y in SAMPLE_POSITIONS)

# lp_setup_add_scissor_planes adds 127/256 to every scissor plane with multisampling: exact on the right and top,
# but on the left (bottom) the samples of the column (row) outside with x (y) past 127 pass too, unless that
# column is in a tile never binned (the box starts at a multiple of 64, llvmpipe's tile size)
LEFT_LEAK = sum(1 << s for s, (x, _) in enumerate(SAMPLE_POSITIONS) if x > 127)     # samples 1 and 3
BOTTOM_LEAK = sum(1 << s for s, (_, y) in enumerate(SAMPLE_POSITIONS) if y > 127)   # samples 2 and 3
TILE = 64


@kernel
def snap_at_corner(window_coordinate):
    """round_half_even(float32(x * 256)): multisampling snaps without the half-pixel offset (lp_setup_tri.c
    calc_fixed_position, pixel_offset 0)."""
    return np.int64(np.rint(window_coordinate * np.float32(FIXED_ONE)))


@kernel
def corner_pixel_bounds(x0, x1, x2, limit):
    """The pixels a triangle's samples can lie in: min >> 8 .. (max - 1) >> 8 (lp_setup_tri.c), within [0, limit)."""
    low = min(x0, min(x1, x2))
    high = max(x0, max(x1, x2))
    return max(low >> SUBPIXEL_BITS, 0), min((high - 1) >> SUBPIXEL_BITS, limit - 1)


@kernel
def leaky_scissored(first, last, start, end):
    """A triangle's pixels first..last along one axis within the scissor's start..end - 1, as multisampling lets
    its samples through: a column (row) early, unless the box starts at a tile edge; none if the triangle's
    box misses the scissor's (llvmpipe then bins it nowhere)."""
    low, high = max(first, start), min(last, end - 1)
    if low > high:
        return low, high
    return max(first, start - 1 if start % TILE != 0 else start), high


@kernel
def sample_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, sample_x, sample_y, first, last):
    """The pixels first..last of row py whose sample at (sample_x, sample_y) (1/256 pixel from the corner) is
    covered: E = c - dcdx (256 px + sx) + dcdy (256 py + sy) > 0 on every edge (lp_rast_tri_tmp.h do_block_4)."""
    return row_span(c0 - dcdx0 * sample_x + dcdy0 * sample_y, dcdx0, dcdy0,
                    c1 - dcdx1 * sample_x + dcdy1 * sample_y, dcdx1, dcdy1,
                    c2 - dcdx2 * sample_x + dcdy2 * sample_y, dcdx2, dcdy2, py, first, last)


@kernel
def in_span(px, first, last, bit):
    """A sample's bit of pixel px's coverage mask, from the sample's span in its row."""
    return bit if first <= px <= last else 0


@kernel
def covered_pixels(first0, last0, first1, last1, first2, last2, first3, last3):
    """The pixels of a row with some sample covered, from each sample's span: first..last (first > last: none)."""
    first, last = first0, last0
    for sample_first, sample_last in ((first1, last1), (first2, last2), (first3, last3)):
        if sample_first > sample_last:
            continue
        if first > last:
            first, last = sample_first, sample_last
        else:
            first, last = min(first, sample_first), max(last, sample_last)
    return first, last
