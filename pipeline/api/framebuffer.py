"""moderngl.Framebuffer: attachments, viewport, masks, clear() and read()."""
import numpy as np

from ..fragment import output_merge, pixel_formats
from .depth_texture import DepthTexture
from .errors import Error
from .renderbuffer import Renderbuffer
from .strict import StrictAttributes
from .texture import Texture


class Framebuffer(StrictAttributes):
    _PUBLIC = ("ctx", "color_attachments", "depth_attachment", "size", "width", "height", "viewport", "color_mask",
               "depth_mask", "extra")

    def __init__(self, ctx, color_attachments=(), depth_attachment=None):
        if isinstance(color_attachments, (Renderbuffer, Texture)):
            color_attachments = (color_attachments,)
        color_attachments = tuple(color_attachments)
        if not color_attachments and depth_attachment is None:
            raise Error("framebuffer: needs at least one attachment")
        if len(color_attachments) > 1:
            raise Error("framebuffer: several colour attachments are not supported yet")
        for attachment in color_attachments:
            if not _colour_attachment(attachment):
                raise Error("framebuffer: colour attachments must be colour renderbuffers or 4-component 'f1' "
                            f"textures (RGBA8), not {_described(attachment)}")
        if depth_attachment is not None and not (isinstance(depth_attachment, (Renderbuffer, DepthTexture))
                                                 and depth_attachment.depth is True):
            raise Error("framebuffer: the depth attachment must be a depth_renderbuffer or a depth_texture, not "
                        f"{_described(depth_attachment)}")
        sizes = {a.size for a in color_attachments + ((depth_attachment,) if depth_attachment else ())}
        if len(sizes) != 1:
            raise Error(f"framebuffer: attachment sizes differ: {sorted(sizes)}")
        if 0 in next(iter(sizes)):
            raise Error(f"framebuffer: attachments of size {next(iter(sizes))} are incomplete (as in GL)")
        self.ctx = ctx
        self.color_attachments = color_attachments
        self.depth_attachment = depth_attachment
        self.size = sizes.pop()
        self.width, self.height = self.size
        self.viewport = (0, 0, self.width, self.height)
        self.extra = None
        self._scissor, self._scissor_enabled = (0, 0, self.width, self.height), False
        self.color_mask = (True, True, True, True)
        self.depth_mask = True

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
        if self.ctx.fbo is self:                       # moderngl applies it at once to the bound framebuffer
            self.use_scissor()

    def use_scissor(self):
        """GL's scissor state after moderngl's use() or scissor setter: this framebuffer's, if enabled."""
        self.ctx._scissor_box = self._scissor if self._scissor_enabled else None

    def use(self):
        self.ctx.fbo = self
        self.use_scissor()
        self.ctx._active_color_mask = tuple(bool(c) for c in self.color_mask)

    def clear(self, red=0.0, green=0.0, blue=0.0, alpha=0.0, depth=1.0, *, viewport=None, color=None):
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
        packed = pixel_formats.clear_rgba8(red, green, blue, alpha)
        # as moderngl: the framebuffer's colour mask reaches GL at use() and at clear(), then stays
        self.ctx._active_color_mask = tuple(bool(c) for c in self.color_mask)
        mask = output_merge.write_mask(self.ctx._active_color_mask)
        for attachment in self.color_attachments:
            pixels = attachment.packed[rows, cols]
            if mask == 0xFFFFFFFF:
                pixels.fill(packed)
            else:
                pixels[...] = (pixels & ~mask) | (packed & mask)
        if self.depth_attachment is not None and self.depth_mask:
            self.depth_attachment.array[rows, cols] = pixel_formats.clear_z24(depth)
        self._written()

    def _written(self):
        """After a clear or a draw: the attached textures' texels changed, so their sampling views (cached by
        version) are stale."""
        for attachment in self.color_attachments + (self.depth_attachment,):
            if isinstance(attachment, Texture):
                attachment.version += 1

    def read(self, viewport=None, components=3, *, attachment=0, alignment=1, dtype="f1", clamp=False):
        if viewport is None:
            x, y, w, h = 0, 0, self.width, self.height
        else:
            x, y, w, h = (0, 0, *viewport) if len(viewport) == 2 else viewport
        if x < 0 or y < 0 or x + w > self.width or y + h > self.height:
            raise Error(f"read: viewport {(x, y, w, h)} is outside the {self.width}x{self.height} framebuffer")
        if attachment == -1:
            if self.depth_attachment is None:
                raise Error("read: the framebuffer has no depth attachment")
            z24 = self.depth_attachment.array[y:y + h, x:x + w]
            pixels = pixel_formats.z24_to_float(z24)[..., None]
            if dtype != "f4":
                raise Error("read: depth is read with dtype='f4'")
        else:
            if attachment >= len(self.color_attachments):
                raise Error(f"read: no colour attachment {attachment}")
            if components not in (1, 2, 3, 4):
                raise Error(f"read: components must be 1 to 4, not {components}")
            pixels = self.color_attachments[attachment].array[y:y + h, x:x + w, :components]
            if dtype == "f4":
                pixels = pixels.astype(np.float32) / np.float32(255)
            elif dtype != "f1":
                raise Error(f"read: dtype {dtype!r} is not supported ('f1' or 'f4')")
        row = pixels.shape[1] * pixels.shape[2] * pixels.dtype.itemsize
        padded = (row + alignment - 1) // alignment * alignment
        rows = pixels.reshape(h, row).view(np.uint8) if pixels.dtype == np.uint8 else \
            np.ascontiguousarray(pixels).view(np.uint8).reshape(h, row)
        if padded != row:
            rows = np.concatenate([rows, np.zeros((h, padded - row), np.uint8)], axis=1)
        return rows.tobytes()

    def release(self):
        pass


def _colour_attachment(attachment):
    """An RGBA8 colour renderbuffer, or an RGBA8 2D texture (its level 0 is drawn into as the renderbuffer's
    storage is)."""
    if isinstance(attachment, Renderbuffer):
        return not attachment.depth
    return (type(attachment) is Texture and attachment.components == 4 and attachment.dtype == "f1")


def _described(attachment):
    if isinstance(attachment, Texture):
        return f"a {attachment.components}-component {attachment.dtype!r} {type(attachment).__name__}"
    return type(attachment).__name__
