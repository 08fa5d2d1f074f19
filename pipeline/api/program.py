"""moderngl.Program with its Uniform and Attribute members: a linked, compiled pair of Python shaders."""
import numpy as np

from ..compiler.interface import Variable
from ..compiler.kernel_module import compile_program
from ..shading.types import array_parts, component_type, size
from ..compiler import quads
from ..compiler.link import link
from ..fragment.render_targets import RGBA8
from ..kernels import fragment_loop
from ..raster.multisample import SINGLE
from ..sampling import texture_state
from ..sampling.binding import UnitBindings
from ..shading.types import SAMPLERS
from .constants import MAX_TEXTURE_UNITS, TRIANGLES
from .errors import Error, as_bytes
from .strict import StrictAttributes


class _Member:
    """A named variable of a program, as moderngl's Uniform and Attribute describe it."""

    def __init__(self, name, variable):
        self.name = name
        self._variable = variable

    @property
    def dimension(self):
        """Components of one value (of one element, for an array), as moderngl counts them."""
        parts = array_parts(self._variable.type)
        return size(parts[0]) if parts else self._variable.size


class Uniform(_Member):
    """A uniform of a program: write(bytes) takes the raw std layout (mat4: 16 float32, column-major)."""

    def __init__(self, name, variable, storage):
        super().__init__(name, variable)
        self._storage = storage

    @property
    def array_length(self):
        parts = array_parts(self._variable.type)
        return parts[1] if parts else 1

    @property
    def gl_type(self):
        return self._variable.type

    def write(self, data):
        data = as_bytes(data)
        if len(data) != self._storage.nbytes:
            raise Error(f"uniform {self.name!r} ({self._variable.type}) takes {self._storage.nbytes} bytes, "
                        f"got {len(data)}")
        self._storage[:] = np.frombuffer(data, self._storage.dtype)

    def read(self):
        return self._storage.tobytes()

    @property
    def _component(self):
        return component_type((array_parts(self._variable.type) or (self._variable.type,))[0])

    @property
    def _words(self):
        """The storage as moderngl reads and writes its values (a uint's int32 words as uint32)."""
        return self._storage.view(np.uint32) if self._component == "uint" else self._storage

    @property
    def value(self):
        """A number or a tuple, as moderngl gives it; for an array, a list of them, one per element."""
        values = [v.item() for v in self._words]
        if self._component == "bool":
            values = [bool(v) for v in values]
        width = self.dimension
        elements = [values[0 + k] if width == 1 else tuple(values[k:k + width]) for k in range(0, len(values), width)]
        return elements if self.array_length > 1 or "[" in self._variable.type else elements[0]

    @value.setter
    def value(self, value):
        values = np.ravel(np.asarray(value, dtype=np.float64))
        if len(values) != len(self._storage):
            raise Error(f"uniform {self.name!r} ({self._variable.type}) takes {len(self._storage)} values, "
                        f"got {len(values)}")
        if not np.issubdtype(self._storage.dtype, np.floating) and not np.all(values == np.round(values)):
            raise Error(f"uniform {self.name!r} is {self._variable.type}: got non-integer values")
        if self._variable.type in SAMPLERS and not np.all((values >= 0) & (values < MAX_TEXTURE_UNITS)):
            raise Error(f"uniform {self.name!r} is a {self._variable.type}: its value is a texture unit, 0 to "
                        f"{MAX_TEXTURE_UNITS - 1}, not {value!r}")
        words = self._words
        limits = np.iinfo(words.dtype) if words.dtype != np.float32 else None
        if limits is not None and self._component != "bool" and not np.all((values >= limits.min) & (values <= limits.max)):
            raise Error(f"uniform {self.name!r} is {self._variable.type}: values must lie in {limits.min}..{limits.max}")
        words[:] = values


class Attribute(_Member):
    def __init__(self, name, variable, location):
        super().__init__(name, variable)
        self.location = location
        self.shape = "i" if variable.is_integer else "f"   # moderngl's letter for the scalars ('i' for uints too)


class Program(StrictAttributes):
    _PUBLIC = ("ctx", "extra")

    def __init__(self, ctx, vertex_shader, fragment_shader):
        self.ctx = ctx
        self.extra = None
        linked = link(vertex_shader, fragment_shader)
        self._linked = linked
        # (attachment formats, primitive, multisampling) -> {fragment-loop variant: CompiledProgram}
        self._compiled = {}
        # compiled now for RGBA8 attachments, so that the shaders' errors are reported here, as GL links
        self._kernels = self._kernels_for((RGBA8,) * len(linked.fragment.colours))
        self._uniform_storage = {name: np.zeros(v.size, np.int32 if v.is_integer else np.float32)
                                 for name, v in linked.uniforms.items()}
        # what the stage loops take: each shader's uniform arrays, in its order (kernels.interface)
        self._uniform_arrays = tuple(tuple(self._uniform_storage[v.name] for v in shader.uniforms)
                                     for shader in (linked.vertex, linked.fragment))
        # the sampler uniforms, (stage, index among the stage's uniforms, variable): at a draw each reads its unit
        self._sampler_uniforms = [(stage, i, v) for stage, shader in enumerate((linked.vertex, linked.fragment))
                                  for i, v in enumerate(shader.uniforms) if v.type in SAMPLERS]
        self._bindings = UnitBindings()
        self._members = {}
        for name, v in linked.uniforms.items():      # a struct uniform's members are uniforms of their own (GL)
            for leaf, type_name, offset in v.leaves:
                leaf_variable = Variable(leaf, type_name)
                storage = self._uniform_storage[name][offset:offset + leaf_variable.size]
                if v.struct is not None and leaf_variable.is_integer:
                    storage = storage.view(np.int32)
                self._members[leaf] = Uniform(leaf, leaf_variable, storage)
        self._attributes = {v.name: v for v in linked.vertex.attributes}
        for location, v in enumerate(linked.vertex.attributes):
            self._members[v.name] = Attribute(v.name, v, location)

    def _kernels_for(self, layout, primitive=TRIANGLES, multisampling=SINGLE):
        """The drawing loop of a primitive (TRIANGLES, POINTS or LINES) into colour attachments of the formats
        `layout` (a tuple of RenderTarget), rasterized as `multisampling` says (raster.multisample), and with
        ctx.stage_times the loop variants that time the fused stages, or with pixel history its recording variant:
        compiled at the first such draw."""
        key = (layout, primitive, multisampling)
        kernels = self._compiled.get(key)
        if kernels is None:
            variants = (fragment_loop.HISTORY,) if self.ctx._history is not None else \
                fragment_loop.STAGES if self.ctx.stage_times is not None else (fragment_loop.DRAW,)
            kernels = self._compiled[key] = {
                variant: compile_program(self._linked, debug=self.ctx.debug, variant=variant, layout=layout,
                                         primitive=primitive, multisampling=multisampling)
                for variant in variants}
        return kernels

    def _draw_uniforms(self):
        """What the stage loops take at a draw: each shader's uniform arrays, a sampler's replaced by the view of
        the texture on its unit (sampling.binding)."""
        if not self._sampler_uniforms:
            return self._uniform_arrays
        stages = [list(arrays) for arrays in self._uniform_arrays]
        builtins = next(iter(self._kernels.values())).builtins   # every variant's are the same
        fbo = self.ctx._bound
        attached = tuple(fbo.color_attachments) + (fbo.depth_attachment,) if fbo is not None else ()
        for stage, i, variable in self._sampler_uniforms:
            unit = int(self._uniform_storage[variable.name][0])
            if any(a is not None and a is self.ctx._textures.get(unit) for a in attached):
                raise Error(f"render: uniform {variable.name!r} reads the texture on unit {unit}, which the "
                            "framebuffer being drawn has as an attachment: a feedback loop, whose result GL "
                            "leaves undefined (GL 3.3 section 4.4.3)")
            view, state = self._bindings.view(self.ctx, unit, variable.type, variable.name)
            _refuse_what_is_not_emulated(variable.name, unit, state, view, stage, builtins)
            stages[stage][i] = view
        return tuple(tuple(arrays) for arrays in stages)

    def __getitem__(self, key):
        try:
            return self._members[key]
        except KeyError:
            raise KeyError(f"program has no uniform or attribute {key!r} "
                           f"(it has: {', '.join(self._members) or 'none'})") from None

    def __setitem__(self, key, value):
        self[key].value = value

    def __contains__(self, name):
        return name in self._members

    def __iter__(self):
        return iter(self._members)

    def get(self, key, default):
        return self._members.get(key, default)

    # as moderngl's for a program with a fragment shader and no geometry shader (the only kind made here)
    is_transform = property(lambda self: False)
    geometry_input = property(lambda self: None)
    geometry_output = property(lambda self: None)
    geometry_vertices = property(lambda self: 0)

    def release(self):
        pass


def _refuse_what_is_not_emulated(name, unit, state, view, stage, builtins):
    """Lookups whose result llvmpipe makes from two quads at once, which the emulator does not do yet: with
    different min and mag filters, its float path chooses between them for a group of 8 pixels (or vertices)
    together (notes/llvmpipe-sampling-soa.md, section 4). texture() in a fragment shader on the 8-bit path
    decides per quad, which the emulator does (compiler/quads.py); textureLod never takes the 8-bit path then."""
    if state.constant or not state.image_filters_differ:
        return
    # a lod per pixel (explicit or from gradients) never takes the 8-bit path with different filters
    explicit = builtins[stage] & {"textureLod", "textureLodOffset", "textureProjLod", "textureProjLodOffset",
                                  "textureGrad", "textureGradOffset", "textureProjGrad", "textureProjGradOffset"}
    implicit = builtins[stage] & set(quads.IMPLICIT_LOOKUPS)
    if explicit:
        used = min(explicit)
    elif stage == 1 and implicit and not view.ints[texture_state.EIGHT_BIT]:
        used = min(implicit)
    else:
        return
    raise Error(f"render: uniform {name!r} (unit {unit}): {used}() with different min and mag filters "
                f"{state.filter} on this texture: llvmpipe chooses between them for a group of 8 pixels at once, "
                "which the emulator does not reproduce yet (give the min and mag filter the same image filter)")
