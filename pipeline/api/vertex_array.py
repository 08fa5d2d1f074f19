"""moderngl.VertexArray: a program with the buffers that feed its attributes; render() draws."""
from dataclasses import dataclass

from ..draw import DrawPlan
from ..geometry import primitive_assembly
from ..geometry.vertex_fetch import BufferFormat, Field, FormatError, parse_format, vertex_sequence
from .buffer import Buffer
from . import constants
from .constants import TRIANGLES
from .errors import Error
from .program import Attribute, Program
from .strict import StrictAttributes


@dataclass
class _Binding:
    buffer: Buffer
    format: BufferFormat
    field: Field


class VertexArray(StrictAttributes):
    _PUBLIC = ("ctx", "mode", "extra")
    # read-only, as moderngl's (the kept draw plan depends on them)
    program = property(lambda self: self._program)
    index_buffer = property(lambda self: self._index_buffer)
    index_element_size = property(lambda self: self._index_element_size)

    def __init__(self, ctx, program, content, index_buffer=None, index_element_size=4, mode=None,
                 skip_errors=False):
        if not isinstance(program, Program):
            raise Error(f"vertex_array: expected a Program, got {type(program).__name__}")
        if index_element_size not in (1, 2, 4):
            raise Error(f"vertex_array: index_element_size must be 1, 2 or 4, not {index_element_size}")
        if index_buffer is not None and not isinstance(index_buffer, Buffer):
            raise Error(f"vertex_array: index_buffer must be a Buffer, not {type(index_buffer).__name__}")
        self.ctx = ctx
        self.extra = None
        self._program = program
        self._index_buffer = index_buffer
        self._index_element_size = index_element_size
        self.mode = TRIANGLES if mode is None else mode
        self._instances = 1
        self._cached_plan = None
        self._bindings = {}
        formats = []                                 # (buffer, its format), one per content entry
        for entry in content:
            if len(entry) < 3:
                raise Error(f"vertex_array: content entry {entry!r} needs (buffer, format, attribute names...)")
            buffer, format_text, *names = entry
            if not isinstance(buffer, Buffer):
                raise Error(f"vertex_array: {type(buffer).__name__} is not a Buffer")
            if format_text is None:                  # moderngl detects it from the attributes' types
                format_text = detect_format(program, names)
            try:
                fmt = parse_format(format_text)
            except FormatError as error:
                raise Error(str(error)) from None
            formats.append((buffer, fmt))
            if len(fmt.fields) != len(names):
                raise Error(f"vertex_array: format {format_text!r} describes {len(fmt.fields)} attributes "
                            f"but {len(names)} names were given ({', '.join(names)})")
            if buffer.size % fmt.stride:
                raise Error(f"vertex_array: buffer of {buffer.size} bytes is not a whole number of "
                            f"{fmt.stride}-byte elements of format {format_text!r}")
            for name, field in zip(names, fmt.fields):
                if name not in program._attributes and skip_errors:
                    continue                         # moderngl: its bytes are skipped, nothing bound
                if name not in program._attributes:
                    raise Error(f"vertex_array: the program has no attribute {name!r} "
                                f"(its attributes: {', '.join(program._attributes) or 'none'})")
                if name in self._bindings:
                    raise Error(f"vertex_array: attribute {name!r} is bound twice")
                self._bindings[name] = _Binding(buffer, fmt, field)
        # every buffer the draw reads, once each: a change to any of them invalidates the kept plan
        self._buffers = list({id(b.buffer): b.buffer for b in self._bindings.values()}.values())
        if index_buffer is not None:
            self._buffers.append(index_buffer)
        missing = [name for name in program._attributes if name not in self._bindings]
        if missing:
            raise Error(f"vertex_array: no buffer provides the attribute(s) {', '.join(map(repr, missing))} "
                        "that the vertex shader reads")
        self._vertices = _detected_vertices(formats, index_buffer, index_element_size)

    @property
    def vertices(self):
        """What render() draws by default: counted when the vertex array was made, as moderngl counts it (the
        index buffer's entries, else the fewest vertices of the per-vertex buffers; -1 if it cannot tell), and
        settable, as there. Later changes to the buffers' sizes do not change it."""
        return self._vertices

    @vertices.setter
    def vertices(self, value):
        self._vertices = int(value)

    @property
    def instances(self):
        """The instances render() draws by default (1 at first)."""
        return self._instances

    @instances.setter
    def instances(self, value):
        self._instances = int(value)

    def _plans(self, mode, vertices, first, instances, first_provoking):
        """The draw's plans (draw.DrawPlan), kept while the buffers and the arguments stay the same: one, or with
        primitive-restart indices one per run between them (drawn in turn, as Mesa draws them)."""
        key = (mode, vertices, first, instances, first_provoking, tuple((b.version, b.size) for b in self._buffers))
        if self._cached_plan is None or self._cached_plan[0] != key:
            index_data = self.index_buffer.data if self.index_buffer is not None else None
            sequence = vertex_sequence(index_data, self.index_element_size, first, vertices)
            ranges = [(0, len(sequence))] if index_data is None else \
                primitive_assembly.restarted_ranges(sequence, self.index_element_size)
            if len(ranges) > 1 and instances > 1:   # Mesa runs the restarted runs inside each instance
                raise Error(f"render: primitive restart (index {primitive_assembly.RESTART_INDEX:#x}) in a draw of "
                            f"{instances} instances is not supported by the emulator (one instance is)")
            plans = [DrawPlan(self.program._linked, self._bindings, sequence[start:end], mode, instances,
                              index_data is not None, self.index_element_size, first_provoking, first + start)
                     for start, end in ranges]
            self._cached_plan = (key, plans)
        return self._cached_plan[1]

    def render(self, mode=None, vertices=-1, first=0, instances=-1):
        mode = self.mode if mode is None else mode
        if vertices < 0 and self.vertices < 0:
            raise Error("render: cannot detect the number of vertices (as moderngl: give vertices=, or a per-vertex "
                        "buffer first in the content)")
        vertices = self.vertices if vertices < 0 else vertices
        instances = self.instances if instances < 0 else instances
        if mode not in primitive_assembly.DRAWN_MODES:
            name = next((n for n in constants.MODES if getattr(constants, n) == mode), None)
            if name is None:
                raise Error(f"render: {mode!r} is not a primitive mode ({', '.join(constants.MODES)})")
            if name.endswith("ADJACENCY"):
                raise Error(f"render: {name} needs a geometry shader, which the emulator does not have (GL: "
                            "GL_INVALID_OPERATION without one)")
            raise Error(f"render: {name} is not drawn by the emulator")
        if first < 0:
            raise Error(f"render: first must not be negative ({first})")
        self.ctx._draw(self, mode, vertices, first, instances)

    def release(self):
        pass


def _detected_vertices(formats, index_buffer, index_element_size):
    """moderngl's count of a vertex array's vertices (MGLContext_vertex_array): the index buffer's entries, else
    the first content entry's vertices if it is per vertex, then the fewest of the later per-vertex entries' (if
    the first is per instance the count stays -1: moderngl's render() then cannot detect it)."""
    if index_buffer is not None:
        return index_buffer.size // index_element_size
    count = -1
    for i, (buffer, fmt) in enumerate(formats):
        if fmt.divisor:
            continue
        if i == 0 or count > buffer.size // fmt.stride:
            count = buffer.size // fmt.stride
    return count


def detect_format(program, names):
    """The tightly packed format of the named attributes, as moderngl.detect_format: vec3 -> '3f', int -> 'i'."""
    parts = []
    for name in names:
        attribute = program[name]
        if not isinstance(attribute, Attribute):
            raise Error(f"vertex_array: {name!r} is a uniform, not an attribute")
        parts.append(f"{attribute.dimension if attribute.dimension > 1 else ''}{attribute.shape}")
    return " ".join(parts)
