"""moderngl.Buffer: bytes that vertex arrays read."""
import re

from .errors import Error, as_bytes
from .strict import StrictAttributes


class Buffer(StrictAttributes):
    _PUBLIC = ("ctx", "version", "extra")
    dynamic = property(lambda self: self._dynamic, doc="the usage hint given (read-only, as moderngl's)")

    def __init__(self, ctx, data=None, reserve=0, dynamic=False):
        if data is not None and reserve:
            raise Error("buffer: give data or reserve, not both")
        if data is None and not reserve:
            raise Error("buffer: missing data or reserve (as moderngl)")
        self.ctx = ctx
        self.extra = None
        self._dynamic = dynamic
        if isinstance(reserve, str):
            reserve = strsize(reserve)
        self._data = bytearray(as_bytes(data)) if data is not None else bytearray(int(reserve))
        self.version = 0  # bumped by every change: draws cache what they derive from the contents
        if not self._data:
            raise Error("buffer: the buffer cannot be empty (as moderngl)")

    @property
    def data(self):
        """The contents, read-only and without a copy (draws read vertices straight from it)."""
        return memoryview(self._data).toreadonly()

    @property
    def size(self):
        return len(self._data)

    def write(self, data, offset=0):
        data = as_bytes(data)
        if offset < 0 or offset + len(data) > len(self._data):
            raise Error(f"buffer.write: {len(data)} bytes at offset {offset} do not fit in {len(self._data)} bytes")
        self._data[offset:offset + len(data)] = data
        self.version += 1

    def read(self, size=-1, offset=0):
        end = len(self._data) if size < 0 else offset + size
        if offset < 0 or end > len(self._data):
            raise Error(f"buffer.read: {end - offset} bytes at offset {offset} exceed the buffer's {len(self._data)}")
        return bytes(self._data[offset:end])

    def orphan(self, size=-1):
        self._data = bytearray(len(self._data) if size < 0 else size)
        self.version += 1

    def clear(self):
        self._data[:] = bytes(len(self._data))
        self.version += 1

    def release(self):
        self._data = bytearray()
        self.version += 1


def strsize(text):
    """moderngl's reading of a size given as text (mgl.strsize): digits not starting with 0, then nothing, 'B',
    'KB', 'MB' or 'GB' (powers of 1024)."""
    match = re.fullmatch(r"([1-9][0-9]*)(B|KB|MB|GB)?", text)
    if match is None:
        raise Error(f"buffer: reserve={text!r} is not a size (moderngl's: digits, then B, KB, MB or GB)")
    return int(match[1]) * {None: 1, "B": 1, "KB": 1 << 10, "MB": 1 << 20, "GB": 1 << 30}[match[2]]
