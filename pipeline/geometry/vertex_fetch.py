"""Vertex fetch: moderngl buffer format strings ("3f 3f", "4f1 /i", "2i 12x", ...), the decoding of buffer
bytes into the float32 / int32 arrays the vertex stage reads (one array per attribute, structure of arrays),
and the draw's vertex indices, with every row the draw reads checked to exist."""
import re
from dataclasses import dataclass

import numpy as np

_TOKEN = re.compile(r"^(\d*)([fiux])(\d?)$")
# (kind, byte size) -> numpy dtype of one component in the buffer
_COMPONENT_DTYPES = {
    ("f", 1): np.uint8, ("f", 2): np.float16, ("f", 4): np.float32, ("f", 8): np.float64,
    ("i", 1): np.int8, ("i", 2): np.int16, ("i", 4): np.int32,
    ("u", 1): np.uint8, ("u", 2): np.uint16, ("u", 4): np.uint32,
}


class FormatError(ValueError):
    """A buffer format string that moderngl would not accept, or that does not fit its buffer."""


@dataclass(frozen=True)
class Field:
    """One attribute inside an interleaved vertex: `count` components of `kind`/`size` at `offset` bytes."""
    kind: str          # 'f' (float; size 1 = normalized unsigned byte, as moderngl's f1), 'i' or 'u'
    size: int          # bytes per component
    count: int
    offset: int

    @property
    def dtype(self):
        return _COMPONENT_DTYPES[(self.kind, self.size)]


@dataclass(frozen=True)
class BufferFormat:
    fields: tuple      # the non-padding Fields, in order
    stride: int        # bytes per vertex (or per instance)
    divisor: int       # 0: per vertex ('/v'); 1: per instance ('/i')
    text: str


def parse_format(text: str) -> BufferFormat:
    """Parse a moderngl format string; padding ('x', '3x', 'x4') only moves the offset."""
    tokens = text.split()
    divisor = 0
    if tokens and tokens[-1].startswith("/"):
        suffix = tokens.pop()
        if suffix not in ("/v", "/i"):
            raise FormatError(f"format {text!r}: unsupported divisor {suffix!r} (use '/v' or '/i')")
        divisor = 1 if suffix == "/i" else 0
    if not tokens:
        raise FormatError(f"format {text!r} has no attributes")
    fields, offset = [], 0
    for token in tokens:
        match = _TOKEN.match(token)
        if not match:
            raise FormatError(f"format {text!r}: cannot read {token!r} (expected e.g. '3f', '4f1', '2i', '12x')")
        count = int(match.group(1) or 1)
        kind = match.group(2)
        size = int(match.group(3) or (1 if kind == "x" else 4))
        if count == 0:
            raise FormatError(f"format {text!r}: {token!r} has zero components")
        if kind == "x":
            offset += count * size
            continue
        if (kind, size) not in _COMPONENT_DTYPES:
            raise FormatError(f"format {text!r}: {token!r} has an unsupported component size {size}")
        if count > 4:
            raise FormatError(f"format {text!r}: {token!r} has {count} components (at most 4)")
        fields.append(Field(kind, size, count, offset))
        offset += count * size
    return BufferFormat(tuple(fields), offset, divisor, text)


def decode_field(data: bytes, fmt: BufferFormat, field: Field, rows: int, components: int,
                 integer: bool) -> np.ndarray:
    """Read `rows` elements of one field as a (rows, components) array for a shader input of `components`.

    Missing components take GL's defaults (0, 0, 0, 1) (GL 4.6 section 10.2); extra ones are dropped.
    Float inputs get float32 (f1 normalized: c / 255, GL 4.6 equation 2.2); integer inputs int32.
    """
    raw = np.ndarray((rows, field.count), dtype=field.dtype, buffer=data, offset=field.offset,
                     strides=(fmt.stride, np.dtype(field.dtype).itemsize))
    out_dtype = np.int32 if integer else np.float32
    out = np.zeros((rows, components), out_dtype)
    if components == 4 and field.count < 4:
        out[:, 3] = 1
    n = min(components, field.count)
    out[:, :n] = raw[:, :n]  # converted in place, without a temporary as large as the buffer
    if field.kind == "f" and field.size == 1 and not integer:
        out[:, :n] /= np.float32(255)
    return out


class DrawError(ValueError):
    """A draw that cannot be carried out as asked: the message says which input is wrong."""


def vertex_sequence(index_data, element_size, first, count):
    """The vertex indices the draw walks through, in order: from the index buffer, or first..first+count."""
    if index_data is None:
        return np.arange(first, first + count, dtype=np.int64)
    dtype = {1: np.uint8, 2: np.uint16, 4: np.uint32}[element_size]
    available = len(index_data) // element_size
    if first + count > available:
        raise DrawError(f"the draw reads indices {first}..{first + count - 1} but the index buffer holds "
                        f"{available} indices of {element_size} bytes")
    return np.frombuffer(index_data, dtype=dtype, count=count, offset=first * element_size)


def fetch_attributes(program, bindings, largest_vertex, instances, indices=None, first=0):
    """The shader's attributes as (flat array, divisor) pairs in its order, checking that every row the draw
    reads exists (`indices`: an indexed draw's entries of the index buffer from entry `first`, which an error
    then names)."""
    attributes = []
    for variable in program.vertex.attributes:
        binding = bindings[variable.name]
        data = binding.buffer.data
        rows = len(data) // binding.format.stride if binding.format.stride else 0
        if binding.format.divisor == 0:
            needed = largest_vertex + 1
            what = f"vertex {needed - 1}"
        else:
            needed = (instances - 1) // binding.format.divisor + 1 if instances else 0
            what = f"instance {instances - 1}"
        if needed > rows:
            held = f"({len(data)} bytes, format {binding.format.text!r}) holds only {rows}"
            if binding.format.divisor == 0 and indices is not None:
                entry = int(np.argmax(indices))
                raise DrawError(f"index buffer entry {first + entry} is {int(indices[entry])}, but attribute "
                                f"{variable.name!r}'s buffer {held} vertices")
            raise DrawError(f"attribute {variable.name!r}: the draw reads {what} but its buffer {held}")
        integer = variable.is_integer
        if integer != (binding.field.kind in ("i", "u")):
            raise DrawError(f"attribute {variable.name!r} is {variable.type} in the shader but its buffer "
                            f"format {binding.format.text!r} gives {'integers' if not integer else 'floats'}")
        array = decode_field(data, binding.format, binding.field, rows, variable.size, integer)
        attributes.append((array.reshape(-1), binding.format.divisor))
    return attributes
