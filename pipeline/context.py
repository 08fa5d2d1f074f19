"""The moderngl-compatible API: the subset of moderngl 5.13's Context, Buffer, Program, Uniform,
VertexArray, Renderbuffer and Framebuffer that the emulator implements, with the same names, arguments,
defaults and behaviour, so a scene written for moderngl runs unchanged."""
from dataclasses import dataclass

import numpy as np

from . import culling, depth_test, output_merge, primitive_assembly, shader_compiler
from .draw import DrawError, DrawPlan, FragmentState, draw_triangles, vertex_sequence
from .formats import BufferFormat, Field, FormatError, parse_format

NOTHING, BLEND, DEPTH_TEST, CULL_FACE, RASTERIZER_DISCARD, PROGRAM_POINT_SIZE = 0, 1, 2, 4, 8, 16
POINTS, LINES, LINE_LOOP, LINE_STRIP = 0, 1, 2, 3
TRIANGLES = primitive_assembly.TRIANGLES
TRIANGLE_STRIP = primitive_assembly.TRIANGLE_STRIP
TRIANGLE_FAN = primitive_assembly.TRIANGLE_FAN

_CULL_FACES = {"back": culling.CULL_BACK, "front": culling.CULL_FRONT,
               "front_and_back": culling.CULL_FRONT_AND_BACK}


class Error(Exception):
    """moderngl.Error's counterpart: raised for invalid use of the API."""


def _as_bytes(data):
    if isinstance(data, np.ndarray):
        return np.ascontiguousarray(data).tobytes()
    return bytes(data)


class Buffer:
    def __init__(self, ctx, data=None, reserve=0, dynamic=False):
        if data is not None and reserve:
            raise Error("buffer: give data or reserve, not both")
        if data is None and not reserve:
            raise Error("buffer: missing data or reserve (as moderngl)")
        self.ctx = ctx
        self.dynamic = dynamic
        self._data = bytearray(_as_bytes(data)) if data is not None else bytearray(int(reserve))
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
        data = _as_bytes(data)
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


class Uniform:
    """A uniform of a program: write(bytes) takes the raw std layout (mat4: 16 float32, column-major)."""

    def __init__(self, name, variable, storage):
        self.name = name
        self._variable = variable
        self._storage = storage

    @property
    def dimension(self):
        return self._variable.size

    @property
    def array_length(self):
        return 1

    @property
    def gl_type(self):
        return self._variable.type

    def write(self, data):
        data = _as_bytes(data)
        if len(data) != self._storage.nbytes:
            raise Error(f"uniform {self.name!r} ({self._variable.type}) takes {self._storage.nbytes} bytes, "
                        f"got {len(data)}")
        self._storage[:] = np.frombuffer(data, self._storage.dtype)

    def read(self):
        return self._storage.tobytes()

    @property
    def value(self):
        values = tuple(v.item() for v in self._storage)
        if self._variable.type == "bool":
            return bool(values[0])
        return values[0] if len(values) == 1 else values

    @value.setter
    def value(self, value):
        values = np.ravel(np.asarray(value, dtype=np.float64))
        if len(values) != len(self._storage):
            raise Error(f"uniform {self.name!r} ({self._variable.type}) takes {len(self._storage)} values, "
                        f"got {len(values)}")
        if not np.issubdtype(self._storage.dtype, np.floating) and not np.all(values == np.round(values)):
            raise Error(f"uniform {self.name!r} is {self._variable.type}: got non-integer values")
        self._storage[:] = values


class Attribute:
    def __init__(self, name, variable, location):
        self.name = name
        self._variable = variable
        self.location = location

    @property
    def dimension(self):
        return self._variable.size

    @property
    def shape(self):
        return "i" if self._variable.type in ("int", "bool") else "f"


class Program:
    def __init__(self, ctx, vertex_shader, fragment_shader):
        self.ctx = ctx
        linked = shader_compiler.link(vertex_shader, fragment_shader)
        self._compiled = shader_compiler.compile_program(linked, debug=ctx.debug)
        self._linked = linked
        self._uniform_storage = {
            name: np.zeros(v.size, np.int32 if v.type in ("int", "bool") else np.float32)
            for name, v in linked.uniforms.items()}
        self._members = {name: Uniform(name, v, self._uniform_storage[name]) for name, v in linked.uniforms.items()}
        builtins = shader_compiler.VERTEX_BUILTINS
        attributes = [v for v in linked.vertex.inputs if v.name not in builtins]
        self._attributes = {v.name: v for v in attributes}
        for location, v in enumerate(attributes):
            self._members[v.name] = Attribute(v.name, v, location)

    def __getitem__(self, name):
        try:
            return self._members[name]
        except KeyError:
            raise KeyError(f"program has no uniform or attribute {name!r} "
                           f"(it has: {', '.join(self._members) or 'none'})") from None

    def __setitem__(self, name, value):
        self[name].value = value

    def __contains__(self, name):
        return name in self._members

    def __iter__(self):
        return iter(self._members)

    def get(self, name, default):
        return self._members.get(name, default)

    def release(self):
        pass


@dataclass
class _Binding:
    buffer: Buffer
    format: BufferFormat
    field: Field


class VertexArray:
    def __init__(self, ctx, program, content, index_buffer=None, index_element_size=4, mode=None):
        if not isinstance(program, Program):
            raise Error(f"vertex_array: expected a Program, got {type(program).__name__}")
        if index_element_size not in (1, 2, 4):
            raise Error(f"vertex_array: index_element_size must be 1, 2 or 4, not {index_element_size}")
        if index_buffer is not None and not isinstance(index_buffer, Buffer):
            raise Error(f"vertex_array: index_buffer must be a Buffer, not {type(index_buffer).__name__}")
        self.ctx = ctx
        self.program = program
        self.index_buffer = index_buffer
        self.index_element_size = index_element_size
        self.mode = TRIANGLES if mode is None else mode
        self.instances = 1
        self._cached_plan = None
        self._bindings = {}
        for entry in content:
            if len(entry) < 3:
                raise Error(f"vertex_array: content entry {entry!r} needs (buffer, format, attribute names...)")
            buffer, format_text, *names = entry
            if not isinstance(buffer, Buffer):
                raise Error(f"vertex_array: {type(buffer).__name__} is not a Buffer")
            try:
                fmt = parse_format(format_text)
            except FormatError as error:
                raise Error(str(error)) from None
            if len(fmt.fields) != len(names):
                raise Error(f"vertex_array: format {format_text!r} describes {len(fmt.fields)} attributes "
                            f"but {len(names)} names were given ({', '.join(names)})")
            if buffer.size % fmt.stride:
                raise Error(f"vertex_array: buffer of {buffer.size} bytes is not a whole number of "
                            f"{fmt.stride}-byte elements of format {format_text!r}")
            for name, field in zip(names, fmt.fields):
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

    @property
    def vertices(self):
        if self.index_buffer is not None:
            return self.index_buffer.size // self.index_element_size
        counts = [b.buffer.size // b.format.stride for b in self._bindings.values() if b.format.divisor == 0]
        return min(counts) if counts else 0

    def _plan(self, mode, vertices, first, instances):
        """The draw's plan (draw.DrawPlan), kept while the buffers and the arguments stay the same."""
        key = (mode, vertices, first, instances, tuple((b.version, b.size) for b in self._buffers))
        if self._cached_plan is None or self._cached_plan[0] != key:
            index_data = self.index_buffer.data if self.index_buffer is not None else None
            sequence = vertex_sequence(index_data, self.index_element_size, first, vertices)
            plan = DrawPlan(self.program._linked, self._bindings, sequence, mode, instances,
                            index_data is not None, self.index_element_size)
            self._cached_plan = (key, plan)
        return self._cached_plan[1]

    def render(self, mode=None, vertices=-1, *, first=0, instances=-1):
        mode = self.mode if mode is None else mode
        vertices = self.vertices if vertices < 0 else vertices
        instances = self.instances if instances < 0 else instances
        if mode not in primitive_assembly.TRIANGLE_MODES:
            raise Error(f"render: mode {mode} is not supported yet (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)")
        if first < 0:
            raise Error(f"render: first must not be negative ({first})")
        self.ctx._draw(self, mode, vertices, first, instances)

    def release(self):
        pass


def detect_format(program, names):
    """The tightly packed format of the named attributes, as moderngl.detect_format: vec3 -> '3f', int -> 'i'."""
    parts = []
    for name in names:
        attribute = program[name]
        if not isinstance(attribute, Attribute):
            raise Error(f"vertex_array: {name!r} is a uniform, not an attribute")
        parts.append(f"{attribute.dimension if attribute.dimension > 1 else ''}{attribute.shape}")
    return " ".join(parts)


class Renderbuffer:
    def __init__(self, ctx, size, components=4, samples=0, dtype="f1", depth=False):
        width, height = size
        if width < 0 or height < 0:
            raise Error(f"renderbuffer: size must not be negative, got {size}")
        if samples not in (0, 1):
            raise Error("renderbuffer: multisampling is not supported yet")
        if not depth and (dtype != "f1" or components != 4):
            raise Error("renderbuffer: only 4-component 'f1' (RGBA8) colour renderbuffers are supported")
        self.ctx = ctx
        self.size = (int(width), int(height))
        self.width, self.height = self.size
        self.components = 1 if depth else components
        self.samples = samples
        self.dtype = dtype
        self.depth = depth
        if depth:
            self.array = np.zeros((self.height, self.width), np.uint32)
        else:
            self.array = np.zeros((self.height, self.width, 4), np.uint8)
            self.packed = self.array.view(np.uint32).reshape(self.height, self.width)  # RGBA8 as uint32

    def release(self):
        pass


def _float_to_unorm8(value):
    """Clear colours as Mesa packs them (util_format float_to_ubyte): exact round-to-nearest of f*255."""
    f = np.float32(value)
    if not f > 0:
        return 0
    if f >= 1:
        return 255
    magic = np.float32(f * np.float32(255.0 / 256.0)) + np.float32(32768.0)
    return int(np.array(magic, np.float32).view(np.uint32) & 0xFF)


class Framebuffer:
    def __init__(self, ctx, color_attachments=(), depth_attachment=None):
        if isinstance(color_attachments, Renderbuffer):
            color_attachments = (color_attachments,)
        color_attachments = tuple(color_attachments)
        if not color_attachments and depth_attachment is None:
            raise Error("framebuffer: needs at least one attachment")
        if len(color_attachments) > 1:
            raise Error("framebuffer: several colour attachments are not supported yet")
        for attachment in color_attachments:
            if not isinstance(attachment, Renderbuffer) or attachment.depth:
                raise Error("framebuffer: colour attachments must be colour renderbuffers")
        if depth_attachment is not None and not (isinstance(depth_attachment, Renderbuffer) and depth_attachment.depth):
            raise Error("framebuffer: the depth attachment must be a depth_renderbuffer")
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
        self.scissor = None
        self.color_mask = (True, True, True, True)
        self.depth_mask = True

    def use(self):
        self.ctx.fbo = self
        self.ctx._active_color_mask = tuple(bool(c) for c in self.color_mask)

    def clear(self, red=0.0, green=0.0, blue=0.0, alpha=0.0, depth=1.0, *, viewport=None, color=None):
        if color is not None:
            red, green, blue, alpha = (tuple(color) + (0.0, 0.0, 0.0, 0.0))[:4]
        if viewport is None:
            rows, cols = slice(0, self.height), slice(0, self.width)
        else:
            x, y, w, h = (0, 0, *viewport) if len(viewport) == 2 else viewport
            rows = slice(max(y, 0), max(min(y + h, self.height), 0))
            cols = slice(max(x, 0), max(min(x + w, self.width), 0))
        packed = np.array([_float_to_unorm8(v) for v in (red, green, blue, alpha)], np.uint8).view(np.uint32)[0]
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
            self.depth_attachment.array[rows, cols] = depth_test.clear_value(depth)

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
            pixels = depth_test.to_float(z24)[..., None]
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


class Context:
    """The emulator's context (pipeline.create_context())."""

    def __init__(self, debug=False):
        self.debug = debug
        self.fbo = None
        self._active_color_mask = (True, True, True, True)  # see Framebuffer.use and clear
        self._flags = NOTHING
        self.cull_face = "back"
        self.front_face = "ccw"
        self._depth_func = "<"
        self.info = {"GL_RENDERER": "pipeline emulator (CPU, Numba)", "GL_VENDOR": "pipeline",
                     "GL_VERSION": "3.3 emulated"}
        self.version_code = 330

    # -- state
    def enable(self, flags):
        self._flags |= flags

    def disable(self, flags):
        self._flags &= ~flags

    def enable_only(self, flags):
        self._flags = flags

    @property
    def depth_func(self):
        return self._depth_func

    @depth_func.setter
    def depth_func(self, value):
        if value not in depth_test.FUNCTIONS:
            raise Error(f"depth_func must be one of {', '.join(depth_test.FUNCTIONS)}, not {value!r}")
        self._depth_func = value

    @property
    def viewport(self):
        return self.fbo.viewport if self.fbo is not None else None

    @viewport.setter
    def viewport(self, value):
        if self.fbo is None:
            raise Error("viewport: no framebuffer is bound (call fbo.use())")
        value = tuple(int(v) for v in value)
        self.fbo.viewport = (0, 0, *value) if len(value) == 2 else value

    # -- objects
    def buffer(self, data=None, *, reserve=0, dynamic=False):
        return Buffer(self, data, reserve, dynamic)

    def program(self, *, vertex_shader, fragment_shader, geometry_shader=None, tess_control_shader=None,
                tess_evaluation_shader=None, varyings=(), fragment_outputs=None, attributes=None):
        if geometry_shader or tess_control_shader or tess_evaluation_shader:
            raise Error("program: only vertex and fragment shaders are supported")
        return Program(self, vertex_shader, fragment_shader)

    def vertex_array(self, *args, **kwargs):
        """vertex_array(program, content, index_buffer=None, index_element_size=4, *, mode=None), or
        moderngl's short form vertex_array(program, buffer, *attribute_names, index_buffer=None, ...)."""
        if len(args) > 2 and isinstance(args[1], Buffer):
            return self.simple_vertex_array(*args, **kwargs)
        return self._vertex_array(*args, **kwargs)

    def _vertex_array(self, program, content, index_buffer=None, index_element_size=4, *, skip_errors=False,
                      mode=None):
        return VertexArray(self, program, content, index_buffer, index_element_size, mode)

    def simple_vertex_array(self, program, buffer, *attributes, index_buffer=None, index_element_size=4,
                            mode=None):
        content = [(buffer, detect_format(program, attributes), *attributes)]
        return VertexArray(self, program, content, index_buffer, index_element_size, mode)

    def renderbuffer(self, size, components=4, *, samples=0, dtype="f1"):
        return Renderbuffer(self, size, components, samples, dtype)

    def depth_renderbuffer(self, size, *, samples=0):
        return Renderbuffer(self, size, samples=samples, depth=True)

    def framebuffer(self, color_attachments=(), depth_attachment=None):
        return Framebuffer(self, color_attachments, depth_attachment)

    def simple_framebuffer(self, size, components=4, *, samples=0, dtype="f1"):
        return Framebuffer(self, [self.renderbuffer(size, components, samples=samples, dtype=dtype)],
                           self.depth_renderbuffer(size, samples=samples))

    def clear(self, red=0.0, green=0.0, blue=0.0, alpha=0.0, depth=1.0, *, viewport=None, color=None):
        self.fbo.clear(red, green, blue, alpha, depth, viewport=viewport, color=color)

    def finish(self):
        pass

    def release(self):
        pass

    # -- drawing
    def _draw(self, vao, mode, vertices, first, instances):
        fbo = self.fbo
        if fbo is None:
            raise Error("render: no framebuffer is bound (call fbo.use())")
        if vertices == 0 or instances == 0 or not fbo.color_attachments:
            return
        if self._flags & RASTERIZER_DISCARD:
            return
        if self.cull_face not in _CULL_FACES:
            raise Error(f"cull_face must be 'back', 'front' or 'front_and_back', not {self.cull_face!r}")
        if self.front_face not in ("ccw", "cw"):
            raise Error(f"front_face must be 'ccw' or 'cw', not {self.front_face!r}")
        has_depth = fbo.depth_attachment is not None
        state = FragmentState(
            cull_mode=_CULL_FACES[self.cull_face] if self._flags & CULL_FACE else culling.CULL_NONE,
            front_is_ccw=self.front_face == "ccw",
            depth_test=bool(self._flags & DEPTH_TEST) and has_depth,
            depth_function=depth_test.FUNCTIONS[self._depth_func],
            depth_write=bool(fbo.depth_mask),
            color_mask=self._active_color_mask)
        depth = fbo.depth_attachment.array if has_depth else np.zeros((1, 1), np.uint32)
        program = vao.program
        try:
            draw_triangles(program._compiled, vao._plan(mode, vertices, first, instances), program._uniform_storage,
                           fbo.color_attachments[0].packed, depth, tuple(fbo.viewport), state)
        except DrawError as error:
            raise Error(f"render: {error}") from None


def create_context(debug=False):
    """A new emulator context. debug=True runs shaders and stage loops as plain Python (slow, steppable)."""
    return Context(debug=debug)
