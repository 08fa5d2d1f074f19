"""moderngl.Framebuffer: colour attachments of any of moderngl's formats and a depth attachment, viewport,
masks, clear() and read()."""
import numpy as np

from ..fragment import pixel_formats
from ..fragment.resolve import resolved_colour, resolved_z24
from ..fragment.render_targets import halves_of
from ..sampling import texel_formats
from .constants import RASTERIZER_DISCARD
from .depth_texture import DepthTexture
from .errors import Error
from .renderbuffer import Renderbuffer
from .strict import StrictAttributes
from .texture import Texture

MAX_COLOR_ATTACHMENTS = 8           # llvmpipe's PIPE_MAX_COLOR_BUFS (GL_MAX_COLOR_ATTACHMENTS)
_ALL = (True, True, True, True)


class Framebuffer(StrictAttributes):
    _PUBLIC = ("ctx", "extra")

    def __init__(self, ctx, color_attachments=(), depth_attachment=None):
        if isinstance(color_attachments, (Renderbuffer, Texture)):
            color_attachments = (color_attachments,)
        color_attachments = tuple(color_attachments)
        if not color_attachments and depth_attachment is None:
            raise Error("framebuffer: needs at least one attachment")
        if len(color_attachments) > MAX_COLOR_ATTACHMENTS:
            raise Error(f"framebuffer: {len(color_attachments)} colour attachments, more than GL's "
                        f"{MAX_COLOR_ATTACHMENTS}")
        for i, attachment in enumerate(color_attachments):
            if not _colour_attachment(attachment):
                raise Error(f"framebuffer: colour attachment {i} must be a colour renderbuffer or a 2D texture, not "
                            f"{_described(attachment)}")
        if len({id(a) for a in color_attachments}) != len(color_attachments):
            raise Error("framebuffer: the same renderbuffer or texture is attached twice")
        if depth_attachment is not None and not (isinstance(depth_attachment, (Renderbuffer, DepthTexture))
                                                 and depth_attachment.depth is True):
            raise Error("framebuffer: the depth attachment must be a depth_renderbuffer or a depth_texture, not "
                        f"{_described(depth_attachment)}")
        sizes = {a.size for a in color_attachments + ((depth_attachment,) if depth_attachment else ())}
        if len(sizes) != 1:
            raise Error(f"framebuffer: attachment sizes differ: {sorted(sizes)}")
        if 0 in next(iter(sizes)):
            raise Error(f"framebuffer: attachments of size {next(iter(sizes))} are incomplete (as in GL)")
        samples = [a.samples for a in color_attachments + ((depth_attachment,) if depth_attachment else ())]
        if len(set(samples)) != 1:        # moderngl compares the counts asked for, though 1, 2 and 4 are all 4x
            raise Error(f"framebuffer: attachments of different sample counts {samples} (moderngl: 'invalid "
                        f"{'depth' if len(set(samples[:len(color_attachments)])) == 1 else 'color'} attachment')")
        self.ctx = ctx
        self._color_attachments = color_attachments
        self._depth_attachment = depth_attachment
        self._size = sizes.pop()
        self._samples = samples[0]
        self.viewport = (0, 0, self.width, self.height)
        self.extra = None
        self._scissor, self._scissor_enabled = (0, 0, self.width, self.height), False
        self._color_masks = [_ALL] * len(color_attachments)
        self._depth_mask = True

    color_attachments = property(lambda self: self._color_attachments)
    depth_attachment = property(lambda self: self._depth_attachment)
    size = property(lambda self: self._size)
    width = property(lambda self: self._size[0])
    height = property(lambda self: self._size[1])
    samples = property(lambda self: self._samples)    # as its attachments were asked for: 0 for 1x, else 4x

    @property
    def viewport(self):
        """(x, y, width, height), the whole framebuffer at first; draws into it use it."""
        return self._viewport

    @viewport.setter
    def viewport(self, value):
        try:
            x, y, width, height = (int(v) for v in value)
        except (TypeError, ValueError):
            raise Error(f"framebuffer.viewport: give (x, y, width, height), not {value!r}") from None
        self._viewport = (x, y, width, height)

    @property
    def depth_mask(self):
        """Whether draws and clear() write the depth attachment (True at first)."""
        return self._depth_mask

    @depth_mask.setter
    def depth_mask(self, value):
        if value is not True and value is not False:       # moderngl's test, and its message
            raise Error(f"the depth_mask must be a bool not {type(value).__name__}")
        self._depth_mask = value
        if self.ctx._bound is self:                    # moderngl calls glDepthMask at once if it is bound
            self.ctx._depth_mask = value

    @property
    def layout(self):
        """The colour attachments' formats (fragment.render_targets.RenderTarget each), in order."""
        return tuple(a.render_target for a in self._color_attachments)

    @property
    def color_mask(self):
        """moderngl's: (r, g, b, a) for a framebuffer of one colour attachment, else one such per attachment."""
        masks = tuple(self._color_masks)
        return masks[0] if len(masks) == 1 else masks

    @color_mask.setter
    def color_mask(self, value):
        try:
            masks = [value] if len(self._color_masks) == 1 else list(value)
            masks = [tuple(bool(c) for c in mask) for mask in masks]
        except TypeError:
            masks = []
        if not masks or len(masks) > len(self._color_masks) or any(len(m) != 4 for m in masks):
            raise Error(f"framebuffer.color_mask: invalid color mask {value!r} (four booleans"
                        f"{', or one such per attachment' if len(self._color_masks) > 1 else ''})")
        self._color_masks[:len(masks)] = masks
        # moderngl 5.13 applies it at once to the bound framebuffer if it has several attachments; one
        # attachment's at the next use() or clear()
        if len(self._color_masks) > 1 and self.ctx._bound is self:
            self._use_color_masks()

    def _use_color_masks(self):
        """glColorMaski for each of its draw buffers, as moderngl's use() and clear() call it."""
        self.ctx._color_masks[:len(self._color_masks)] = self._color_masks

    @property
    def scissor(self):
        """moderngl's: (x, y, width, height), the whole framebuffer until set; None turns the test off."""
        return self._scissor

    @scissor.setter
    def scissor(self, value):
        if value is None:
            self._scissor, self._scissor_enabled = (0, 0, self.width, self.height), False
        else:
            try:
                x, y, width, height = (int(v) for v in value)
            except (TypeError, ValueError):
                raise Error(f"framebuffer.scissor: give (x, y, width, height) or None, not {value!r}") from None
            if width < 0 or height < 0:
                raise Error(f"framebuffer.scissor: a negative size {width}x{height} (GL_INVALID_VALUE)")
            self._scissor, self._scissor_enabled = (x, y, width, height), True
        if self.ctx._bound is self:                    # moderngl applies it at once to the bound framebuffer
            self.use_scissor()

    def use_scissor(self):
        """GL's scissor state after moderngl's use() or scissor setter: this framebuffer's, if enabled."""
        self.ctx._scissor_box = self._scissor if self._scissor_enabled else None

    def use(self):
        self.ctx.fbo = self            # moderngl's record of it (ctx.fbo)...
        self.ctx._bound = self         # ...and GL's binding, which draws and clears use
        self.use_scissor()
        self._use_color_masks()
        self.ctx._depth_mask = self._depth_mask

    def clear(self, red=0.0, green=0.0, blue=0.0, alpha=0.0, depth=1.0, viewport=None, color=None):
        if color is not None:
            red, green, blue, alpha = (tuple(color) + (0.0, 0.0, 0.0, 0.0))[:4]
        # moderngl clears the viewport given (through the scissor), else the scissor's box if it is enabled
        box = viewport if viewport is not None else self._scissor if self._scissor_enabled else None
        if box is None:
            rows, cols = slice(0, self.height), slice(0, self.width)
        else:
            x, y, w, h = (0, 0, *box) if len(box) == 2 else box
            rows = slice(max(y, 0), max(min(y + h, self.height), 0))
            cols = slice(max(x, 0), max(min(x + w, self.width), 0))
        # GL state moderngl's clear() sets and leaves set, for the framebuffer bound too (moderngl.cpp
        # MGLFramebuffer_clear): this framebuffer's colour masks (one attachment's with glColorMask, to every
        # draw buffer; several with glColorMaski each), its depth mask, and its scissor if enabled (else, with a
        # viewport given, the scissor test off)
        if len(self._color_masks) == 1:
            self.ctx._color_masks[:] = self._color_masks * len(self.ctx._color_masks)
        else:
            self._use_color_masks()
        self.ctx._depth_mask = self._depth_mask
        if self._scissor_enabled:
            self.ctx._scissor_box = self._scissor
        elif viewport is not None:
            self.ctx._scissor_box = None
        if self.ctx._flags & RASTERIZER_DISCARD:       # Mesa's glClear does nothing then (main/clear.c)
            return
        if box is not None or any(mask != _ALL for mask in self._color_masks):
            self.ctx._flushed()   # st_Clear draws a quad with state of its own: draw regions computed afresh
        for attachment, mask in zip(self._color_attachments, self._color_masks):
            target = attachment.render_target
            values = _clear_value(target, (red, green, blue, alpha))
            pixels = target.channel_view(attachment.array)[rows, cols]
            for c in range(attachment.components):
                if mask[c]:
                    pixels[..., c] = values[c]
        if self._depth_attachment is not None and self.depth_mask:
            whole = (rows.start, rows.stop, cols.start, cols.stop) == (0, self.height, 0, self.width)
            # a scissored clear is a quad Mesa draws (st_cb_clear.c clear_with_quad): its depth goes through
            # the viewport transform and the fragment's Z24 conversion, not util_pack_z's
            self._depth_attachment.array[rows, cols] = pixel_formats.clear_z24(depth) if whole else \
                pixel_formats.quad_clear_z24(depth)
        self._written()

    def _written(self):
        """After a clear or a draw: the attached textures' texels changed, so their sampling views (cached by
        version) are stale."""
        for attachment in self._color_attachments + (self._depth_attachment,):
            if isinstance(attachment, Texture):
                attachment.version += 1

    def read(self, viewport=None, components=3, attachment=0, alignment=1, dtype="f1", clamp=False):
        if self._samples:
            raise Error("read: a multisampled framebuffer cannot be read (glReadPixels fails with "
                        "GL_INVALID_OPERATION, and moderngl's read() returns uninitialised bytes); resolve it "
                        "into a samples=0 framebuffer with ctx.copy_framebuffer first")
        self.ctx._flushed()
        if viewport is None:
            x, y, w, h = 0, 0, self.width, self.height
        else:
            x, y, w, h = (0, 0, *viewport) if len(viewport) == 2 else viewport
        if x < 0 or y < 0 or x + w > self.width or y + h > self.height:
            raise Error(f"read: viewport {(x, y, w, h)} is outside the {self.width}x{self.height} framebuffer")
        if attachment == -1:
            if self._depth_attachment is None:
                raise Error("read: the framebuffer has no depth attachment")
            z24 = self._depth_attachment.array[y:y + h, x:x + w]
            pixels = pixel_formats.z24_to_float(z24)[..., None]
            if dtype != "f4":
                raise Error("read: depth is read with dtype='f4'")
        else:
            if not 0 <= attachment < len(self._color_attachments):
                raise Error(f"read: no colour attachment {attachment}")
            if components not in (1, 2, 3, 4):
                raise Error(f"read: components must be 1 to 4, not {components}")
            source = self._color_attachments[attachment]
            pixels = _read_pixels(source, source.array[y:y + h, x:x + w], components, dtype, clamp)
        row = pixels.shape[1] * pixels.shape[2] * pixels.dtype.itemsize
        padded = (row + alignment - 1) // alignment * alignment
        rows = np.ascontiguousarray(pixels).view(np.uint8).reshape(h, row)
        if padded != row:
            rows = np.concatenate([rows, np.zeros((h, padded - row), np.uint8)], axis=1)
        return rows.tobytes()

    def release(self):
        pass


def _colour_attachment(attachment):
    """A colour renderbuffer, or a 2D texture (its level 0 is drawn into as the renderbuffer's storage is)."""
    if isinstance(attachment, Renderbuffer):
        return not attachment.depth
    return type(attachment) is Texture


def _described(attachment):
    if isinstance(attachment, Texture):
        return f"a {attachment.components}-component {attachment.dtype!r} {type(attachment).__name__}"
    return type(attachment).__name__


def _clear_value(target, colour):
    """The stored components glClear writes for the clear colour: what a fragment output of the colour's
    float32 bits stores on the target's format (notes/llvmpipe-render-targets.md section 6; an integer
    format reads the bits as its own signedness, saturated)."""
    values = np.array(colour, np.float32)
    if target.output_kind == "float":
        return list(stored_channels(target, values))
    bits = values.view(np.int32 if target.output_kind == "int" else np.uint32).astype(np.int64)
    info = np.iinfo(target.texel_format.storage)
    return list(np.clip(bits, info.min, info.max))


def stored_channels(target, values):
    """float32 values as a float format stores a fragment output (render_targets): bytes, a half's bits
    (toward zero) or the floats."""
    if target.dtype == "f1":
        return to_unorm8_array(values)
    if target.dtype == "f2":
        return halves_of(np.ascontiguousarray(values, np.float32))
    return values.astype(np.float32)


def as_float(source, pixels):
    """A float format's stored values as float32, as the GL reads them back: an 8-bit value as
    k * float32(1/255) (llvmpipe's unorm-to-float multiply; k / 255 differs), a half widened."""
    if source.dtype == "f1":
        return pixels.astype(np.float32) * np.float32(1.0 / 255.0)
    return pixels.astype(np.float32)


def padded(values, components, one):
    """The values with the channels a format lacks as GL's (0, 0, 1), to `components`."""
    stored = values.shape[2]
    if components > stored:
        filler = np.zeros(values.shape[:2] + (4 - stored,), values.dtype)
        filler[..., -1] = one
        values = np.concatenate([values, filler], axis=2)
    return values[..., :components]


def _read_pixels(source, pixels, components, dtype, clamp):
    """glReadPixels of a colour attachment's pixels (height, width, its components) as `components` of
    `dtype`, as Mesa converts them (notes/llvmpipe-render-targets.md section 7): the same dtype bit for bit;
    between float formats through float32 (an 8-bit value as k * float32(1/255); halves packed to the nearest,
    overflowing to inf), clamped to [0, 1] if asked; between integer formats saturated. Components the format
    lacks read as (0, 0, 1)."""
    target = source.render_target
    wanted = texel_formats.texel_format(dtype, "read")
    integer_source, integer_read = target.output_kind != "float", wanted.kind in (texel_formats.INT,
                                                                                  texel_formats.UINT)
    if integer_source != integer_read:
        raise Error(f"read: a {target} attachment cannot be read as dtype {dtype!r} (GL_INVALID_OPERATION: integer "
                    "formats are read as integer dtypes, the others as f1, f2 or f4)")
    stored = pixels.shape[2]
    if integer_source:
        values = padded(pixels.astype(np.int64), components, 1)
    else:
        values = as_float(source, pixels)
        if clamp:  # maxps(v, 0) then minps(v, 1): NaN -> 0
            values = np.where(values > 0, values, np.float32(0.0))
            values = np.where(values < 1, values, np.float32(1.0)).astype(np.float32)
        values = padded(values, components, np.float32(1.0))
    if dtype == source.dtype and not (clamp and not integer_source):
        copied = pixels[..., :components]
        if components > stored:
            copied = np.concatenate([copied, _stored_filler(source, values[..., stored:])], axis=2)
        return copied
    if integer_source:
        info = np.iinfo(wanted.storage)
        return np.clip(values, info.min, info.max).astype(wanted.storage)
    if dtype == "f1":
        return to_unorm8_array(values)
    with np.errstate(all="ignore"):
        return values.astype(wanted.storage)       # halves to the nearest, overflowing to inf (readpix.c)


def _stored_filler(source, filler):
    """The missing channels (0, 0, 1) in the format's own storage: 255 for f1, the half 1.0, 1.0, or 1."""
    if source.dtype == "f1":
        return to_unorm8_array(filler)
    return filler.astype(source.render_target.texel_format.storage)


def to_unorm8_array(values):
    """pixel_formats.to_unorm8 over an array."""
    with np.errstate(all="ignore"):
        scaled = values.astype(np.float32) * np.float32(255.0)
    scaled = np.where(scaled > 0, scaled, np.float32(0.0))
    return np.rint(np.minimum(scaled, np.float32(255.0))).astype(np.uint8)


def blit(source, destination, rows, cols):
    """glBlitFramebuffer of one colour attachment's pixels rows x cols (slices), NEAREST, unscaled
    (notes/llvmpipe-render-targets.md section 8): the same format (or RGBA into RGB of its dtype) copied bit
    for bit; float formats through float32 and the destination's own store; integers of one signedness
    saturated to the destination's range. Integer and float, or signed and unsigned, is GL_INVALID_OPERATION.
    A 4x source is resolved (fragment/resolve.py); a 4x destination gets the pixel in every sample; 4x into 4x
    is a copy of every sample."""
    from_target, to_target = source.render_target, destination.render_target
    if from_target.output_kind != to_target.output_kind:
        raise Error(f"copy_framebuffer: a {from_target} attachment cannot be copied into a {to_target} one "
                    "(GL_INVALID_OPERATION: integer and float formats, or signed and unsigned, do not mix)")
    pixels = source.array[rows, cols]
    out = to_target.channel_view(destination.array)[rows, cols]
    from_samples, to_samples = source.samples != 0, destination.samples != 0
    if from_samples and to_samples and (rows, cols) != (slice(0, source.height), slice(0, source.width)):
        raise Error("copy_framebuffer: between multisampled framebuffers under a scissor (or of different sizes) is "
                    "not supported by the emulator (llvmpipe's blitter then copies sample by sample; not measured)")
    if from_samples and to_samples:
        if from_target != to_target:
            raise Error(f"copy_framebuffer: between multisampled attachments of different formats ({from_target} "
                        f"into {to_target}) is not supported by the emulator (llvmpipe copies samples of one format)")
        out[...] = from_target.channel_view(pixels)
        return
    if from_samples and from_target.output_kind != "float":
        raise Error(f"copy_framebuffer: resolving a multisampled {from_target} attachment is not supported by the "
                    "emulator (llvmpipe copies one sample of integer formats; not measured)")
    components = destination.components
    if from_samples:
        converted = stored_channels(to_target, padded(resolved_colour(as_float(source, pixels)), components,
                                                      np.float32(1.0)))
    elif from_target.dtype == to_target.dtype and (from_target.components, components) in ((components, components),
                                                                                           (4, 3)):
        converted = from_target.channel_view(pixels)[..., :components]
    elif to_target.output_kind == "float":
        converted = stored_channels(to_target, padded(as_float(source, pixels), components, np.float32(1.0)))
    else:
        info = np.iinfo(to_target.texel_format.storage)
        converted = np.clip(padded(pixels.astype(np.int64), components, 1), info.min, info.max)
    out[...] = converted[:, :, None] if to_samples else converted


def blit_depth(source, destination, rows, cols, scissored):
    """glBlitFramebuffer's depth, rows x cols: Z24 copied as it is between images of one sample count without
    a scissor (lp_blit's copy), through the blitter's depth shader otherwise (fragment/resolve.py: sample 0,
    round-tripped; measured for 1x with a scissor too)."""
    pixels, out = source.array[rows, cols], destination.array[rows, cols]
    if (source.samples != 0) == (destination.samples != 0) and not scissored:
        out[...] = pixels
        return
    z24 = resolved_z24(pixels if pixels.ndim == 3 else pixels[:, :, None])     # a 1x image: one sample
    out[...] = z24[:, :, None] if out.ndim == 3 else z24
