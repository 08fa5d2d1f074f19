"""moderngl.Context's counterpart: fixed-function state and the factories of the other objects."""
import numpy as np

from ..draw import draw_triangles, draw_triangles_recorded, draw_triangles_timed
from ..history import PixelHistory
from ..fragment import blending, depth_test, output_merge
from ..geometry import clipping, culling, primitive_assembly
from ..geometry.viewport import viewport_transform_constants
from ..shading.types import component_type
from ..raster import interpolation
from ..geometry.vertex_fetch import DrawError
from ..state import PipelineState
from . import constants
from .buffer import Buffer
from ..raster.lines import fixed_line_width
from ..raster.points import WIDE_POINT_THRESHOLD
from .constants import BLEND, CULL_FACE, DEPTH_TEST, MAX_TEXTURE_UNITS, NOTHING, RASTERIZER_DISCARD
from .depth_texture import DepthTexture
from .depth_texture_cube import DepthTextureCube
from .errors import Error
from .framebuffer import MAX_COLOR_ATTACHMENTS, Framebuffer
from .framebuffer import blit as framebuffer_blit
from .framebuffer import blit_depth
from ..raster import multisample
from .program import Program
from .renderbuffer import Renderbuffer
from .sampler import Sampler
from .strict import StrictAttributes
from .texture import Texture
from .texture_3d import Texture3D
from .texture_array import TextureArray
from .texture_cube import TextureCube
from .vertex_array import VertexArray, detect_format

_CULL_FACES = {"back": culling.CULL_BACK, "front": culling.CULL_FRONT,
               "front_and_back": culling.CULL_FRONT_AND_BACK}


class Context(StrictAttributes):
    """The emulator's context (pipeline.create_context())."""

    # moderngl's plain attributes: ctx.fbo is, as there, a record of the last framebuffer use()d, which draws and
    # clears do not read (they go to the one bound, self._bound)
    _PUBLIC = ("debug", "stage_times", "fbo", "version_code", "extra")

    def __init__(self, debug=False, stage_timing=False, history=None):
        if stage_timing and history is not None:
            raise Error("create_context: stage_timing and history cannot be combined (the times would include "
                        "the recording)")
        self.debug = debug
        self.stage_times = {} if stage_timing else None   # seconds per draw.STAGES, summed over the draws
        self._history = None if history is None else PixelHistory(history)  # pipeline/history.py
        self.fbo = None
        self._bound = None        # the framebuffer bound by the last use(): what draws and clears write
        self._depth_mask = True   # GL's glDepthMask, as moderngl's use(), clear() and depth_mask setter leave it
        self._color_masks = [(True,) * 4] * MAX_COLOR_ATTACHMENTS  # GL's, per draw buffer: see Framebuffer.use
        self._flags = NOTHING
        self._cull_face = "back"
        self._front_face = "ccw"
        self._depth_func = "<"
        self._info = {"GL_RENDERER": "pipeline emulator (CPU, Numba)", "GL_VENDOR": "pipeline",
                      "GL_VERSION": "3.3 emulated"}
        self.version_code = 330
        self._scissor_box = None  # GL's scissor test: None (off) or (x, y, width, height), as Framebuffer sets it
        self._textures = {}     # texture unit -> the Texture bound to it (texture.use)
        self._samplers = {}     # texture unit -> the Sampler bound to it (sampler.use), overriding its state
        self.extra = None
        self._polygon_offset = (0.0, 0.0)
        self._wireframe = False
        self._provoking_vertex = constants.LAST_VERTEX_CONVENTION
        self._depth_clamp_range = None
        self._blend_func = constants.DEFAULT_BLENDING * 2              # moderngl sets it at creation (moderngl.cpp)
        self._blend_equation = (constants.FUNC_ADD,) * 2
        self._blend_states = {}   # (blend_func, blend_equation) -> the kernels' blend state, made once each
        self._point_size = 1.0
        self._line_width = 1.0
        self._multisample, self._patch_vertices = True, 3
        # llvmpipe's draw regions: whether they include the viewport rectangle (PROGRAM_POINT_SIZE when they were
        # last computed: at the first draw after a read-back or finish, or when the framebuffer, viewport or
        # scissor changed; notes/llvmpipe-points.md section 2), and what they were computed for
        self._regions_clip_to_viewport = False
        self._regions_of = None
        self._includes = _NoIncludes()

    # -- state
    def enable(self, flags):
        self._flags |= _drawn_flags(flags, "enable")

    def disable(self, flags):
        self._flags &= ~_drawn_flags(flags, "disable")

    def enable_only(self, flags):
        self._flags = _drawn_flags(flags, "enable_only")

    @property
    def depth_func(self):
        return self._depth_func

    @depth_func.setter
    def depth_func(self, value):
        if value not in depth_test.FUNCTIONS:
            raise Error(f"depth_func must be one of {', '.join(depth_test.FUNCTIONS)}, not {value!r}")
        self._depth_func = value

    @property
    def cull_face(self):
        """'back' (moderngl's default), 'front' or 'front_and_back': the faces CULL_FACE culls."""
        return self._cull_face

    @cull_face.setter
    def cull_face(self, value):
        if str(value) not in _CULL_FACES:
            raise Error(f"ctx.cull_face must be 'back', 'front' or 'front_and_back', not {value!r}")
        self._cull_face = str(value)

    @property
    def front_face(self):
        """'ccw' (moderngl's default) or 'cw'."""
        return self._front_face

    @front_face.setter
    def front_face(self, value):
        if str(value) not in ("ccw", "cw"):
            raise Error(f"ctx.front_face must be 'ccw' or 'cw', not {value!r}")
        self._front_face = str(value)

    @property
    def multisample(self):
        """GL_MULTISAMPLE, on at first. It acts only on multisampled framebuffers: on, triangles are rasterized
        per sample; off, as into 1x, their colour going to every sample and their depth to sample 0
        (raster/multisample.py). moderngl 5.13's getter raises NotImplementedError; the emulator's reads it."""
        return self._multisample

    @multisample.setter
    def multisample(self, value):
        if value is not True and value is not False:
            raise Error(f"ctx.multisample must be True or False, not {value!r}")
        self._multisample = value

    max_samples = property(lambda self: multisample.SAMPLES, doc="llvmpipe's GL_MAX_SAMPLES: 4")
    max_integer_samples = property(lambda self: multisample.SAMPLES, doc="llvmpipe's GL_MAX_INTEGER_SAMPLES: 4")

    @property
    def patch_vertices(self):
        """GL_PATCH_VERTICES (3 at first; 1 to llvmpipe's GL_MAX_PATCH_VERTICES, 32). It acts only on PATCHES
        draws, which need tessellation shaders: the emulator has neither (ctx.program refuses the shaders)."""
        return self._patch_vertices

    @patch_vertices.setter
    def patch_vertices(self, value):
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or not 1 <= value <= 32:
            raise Error(f"ctx.patch_vertices must be an integer from 1 to 32 (GL_MAX_PATCH_VERTICES), not {value!r}")
        self._patch_vertices = int(value)

    @property
    def gc_mode(self):
        """None, moderngl's default: objects live while referenced (moderngl then never deletes their GL objects,
        so a texture or sampler dropped while bound stays bound, as here). 'auto' (moderngl deletes the GL object
        of an object garbage-collected, unbinding it) and 'context_gc' (deleted at ctx.gc()) are refused;
        another value is moderngl's ValueError."""
        return None

    @gc_mode.setter
    def gc_mode(self, value):
        if value not in (None, "context_gc", "auto"):
            raise ValueError("Valid  gc modes:", [None, "context_gc", "auto"])    # moderngl's
        if value is not None:
            raise Error(f"ctx.gc_mode = {value!r}: deleting objects when they are garbage-collected (or at ctx.gc()) "
                        "is not supported by the emulator (only None, the default)")

    @property
    def info(self):
        """A few of GL's strings (llvmpipe's ctx.info has about a hundred limits more); read-only, as moderngl's."""
        return self._info

    @property
    def includes(self):
        """moderngl's sources for GLSL #include: Python shaders have no #include, so an entry is refused."""
        return self._includes

    @property
    def polygon_offset(self):
        """(factor, units) of glPolygonOffset; moderngl enables the offset whenever one is non-zero."""
        return self._polygon_offset

    @polygon_offset.setter
    def polygon_offset(self, value):
        try:
            factor, units = (float(np.float32(v)) for v in value)
        except (TypeError, ValueError):
            raise Error(f"ctx.polygon_offset: give (factor, units), not {value!r}") from None
        self._polygon_offset = (factor, units)

    @property
    def wireframe(self):
        """glPolygonMode(GL_FRONT_AND_BACK, GL_LINE) when True: triangles are drawn as their edges, as llvmpipe's
        draw module draws unfilled polygons (geometry/unfilled.py)."""
        return self._wireframe

    @wireframe.setter
    def wireframe(self, value):
        if value is not True and value is not False:       # moderngl's test, and its message
            raise Error(f"invalid value for wireframe: {value!r} (True or False)")
        self._wireframe = value

    @property
    def point_size(self):
        """glPointSize's value, as given (moderngl's getter reads it back): the size of points when
        PROGRAM_POINT_SIZE is off, clamped to [0, 255] then (to 255 at most, and one pixel at least, when on)."""
        return self._point_size

    @point_size.setter
    def point_size(self, value):
        size = float(np.float32(value))
        if not size > 0 and size == size:
            raise Error(f"ctx.point_size must be greater than 0, not {value!r} (GL_INVALID_VALUE)")
        self._point_size = size

    @property
    def line_width(self):
        """glLineWidth's value, as given (moderngl reads it back unclamped): lines are round(width) pixels
        across, the width clamped to [1, 255] (raster/lines.py)."""
        return self._line_width

    @line_width.setter
    def line_width(self, value):
        width = float(np.float32(value))
        if not width > 0 and width == width:
            raise Error(f"ctx.line_width must be greater than 0, not {value!r} (GL_INVALID_VALUE)")
        self._line_width = width

    @property
    def provoking_vertex(self):
        """FIRST_VERTEX_CONVENTION or LAST_VERTEX_CONVENTION (GL's default): the vertex flat varyings come from."""
        return self._provoking_vertex

    @provoking_vertex.setter
    def provoking_vertex(self, value):
        if value not in (constants.FIRST_VERTEX_CONVENTION, constants.LAST_VERTEX_CONVENTION):
            raise Error(f"ctx.provoking_vertex must be FIRST_VERTEX_CONVENTION or LAST_VERTEX_CONVENTION, "
                        f"not {value!r}")
        self._provoking_vertex = value

    @property
    def depth_clamp_range(self):
        """None, or (near, far): as moderngl, GL_DEPTH_CLAMP on with glDepthRange(near, far); None: off, (0, 1)."""
        return self._depth_clamp_range

    @depth_clamp_range.setter
    def depth_clamp_range(self, value):
        if value is not None:
            try:
                near, far = (float(v) for v in value)
            except (TypeError, ValueError):
                raise Error(f"ctx.depth_clamp_range: give None or (near, far), not {value!r}") from None
            value = (near, far)
        self._depth_clamp_range = value

    @property
    def blend_func(self):
        """(source RGB, destination RGB, source alpha, destination alpha) factors; set with two or four."""
        return self._blend_func

    @blend_func.setter
    def blend_func(self, value):
        factors = tuple(int(v) for v in value)
        if len(factors) not in (2, 4) or any(f not in blending.FACTORS for f in factors):
            raise Error(f"ctx.blend_func: give 2 or 4 of GL's blend factors ({', '.join(blending.FACTORS.values())}), "
                        f"not {value!r}")
        self._blend_func = factors * 2 if len(factors) == 2 else factors

    @property
    def blend_equation(self):
        """(RGB, alpha) equations; set with one or two."""
        return self._blend_equation

    @blend_equation.setter
    def blend_equation(self, value):
        equations = tuple(int(v) for v in value) if isinstance(value, (tuple, list)) else (int(value),)
        if len(equations) not in (1, 2) or any(e not in blending.EQUATIONS for e in equations):
            raise Error(f"ctx.blend_equation: give 1 or 2 of {', '.join(blending.EQUATIONS.values())}, not {value!r}")
        self._blend_equation = equations * 2 if len(equations) == 1 else equations

    @property
    def scissor(self):
        """The bound framebuffer's scissor, as moderngl's ctx.scissor."""
        return self._bound.scissor if self._bound is not None else None

    @scissor.setter
    def scissor(self, value):
        if self._bound is None:
            raise Error("ctx.scissor: no framebuffer is bound (call fbo.use())")
        self._bound.scissor = value

    @property
    def viewport(self):
        """The bound framebuffer's viewport, (x, y, width, height), as moderngl's ctx.viewport."""
        return self._bound.viewport if self._bound is not None else None

    @viewport.setter
    def viewport(self, value):
        if self._bound is None:
            raise Error("ctx.viewport: no framebuffer is bound (call fbo.use())")
        self._bound.viewport = value

    # -- objects
    def buffer(self, data=None, reserve=0, dynamic=False):
        return Buffer(self, data, reserve, dynamic)

    def program(self, vertex_shader=None, fragment_shader=None, geometry_shader=None, tess_control_shader=None,
                tess_evaluation_shader=None, task_shader=None, mesh_shader=None, varyings=(), fragment_outputs=None,
                attributes=None, varyings_capture_mode="interleaved"):
        """moderngl's ctx.program with Python shaders. The other stages, transform feedback (varyings, and a
        transform program: fragment_shader None) and moderngl's remapping of attributes are refused;
        fragment_outputs may only give the locations the outputs have anyway (the order they are returned in)."""
        if varyings_capture_mode not in ("interleaved", "separate"):
            raise ValueError("varyings_capture_mode must be interleaved or separate")    # as moderngl
        for name, shader in (("geometry_shader", geometry_shader), ("tess_control_shader", tess_control_shader),
                             ("tess_evaluation_shader", tess_evaluation_shader), ("task_shader", task_shader),
                             ("mesh_shader", mesh_shader)):
            if shader is not None:
                raise Error(f"ctx.program({name}=...): only vertex and fragment shaders are supported by the "
                            "emulator")
        if vertex_shader is None:
            raise Error("ctx.program: a vertex_shader is needed")
        if fragment_shader is None:
            raise Error("ctx.program(fragment_shader=None): a transform program (transform feedback) is not "
                        "supported by the emulator")
        if varyings not in ((), [], None):
            raise Error(f"ctx.program(varyings={varyings!r}): transform feedback is not supported by the emulator")
        if attributes is not None:
            raise Error(f"ctx.program(attributes={attributes!r}): moderngl's renaming of attribute locations is not "
                        "supported by the emulator (attributes are named by the vertex shader's parameters)")
        program = Program(self, vertex_shader, fragment_shader)
        locations = {v.name: i for i, v in enumerate(program._linked.fragment.colours)}
        for name, location in dict(fragment_outputs or {}).items():
            if locations.get(name, -1) != location:
                raise Error(f"ctx.program(fragment_outputs={fragment_outputs!r}): {name!r} at location {location!r} "
                            "is not supported by the emulator; its fragment outputs are at the locations of the "
                            f"order they are returned in: {locations}")
        return program

    def vertex_array(self, *args, **kwargs):
        """vertex_array(program, content, index_buffer=None, index_element_size=4, skip_errors=False, mode=None), or
        moderngl's short form vertex_array(program, buffer, *attribute_names, index_buffer=None, ...)."""
        if len(args) > 2 and isinstance(args[1], Buffer):
            return self.simple_vertex_array(*args, **kwargs)
        return self._vertex_array(*args, **kwargs)

    def _vertex_array(self, program, content, index_buffer=None, index_element_size=4, skip_errors=False,
                      mode=None):
        """moderngl's: skip_errors=True skips the names the program has no attribute for (their bytes too)."""
        return VertexArray(self, program, content, index_buffer, index_element_size, mode, skip_errors)

    def simple_vertex_array(self, program, buffer, *attributes, index_buffer=None, index_element_size=4,
                            mode=None):
        content = [(buffer, detect_format(program, attributes), *attributes)]
        return VertexArray(self, program, content, index_buffer, index_element_size, mode)

    def renderbuffer(self, size, components=4, samples=0, dtype="f1"):
        return Renderbuffer(self, size, components, samples, dtype)

    def depth_renderbuffer(self, size, samples=0):
        return Renderbuffer(self, size, samples=samples, depth=True)

    def framebuffer(self, color_attachments=(), depth_attachment=None):
        return Framebuffer(self, color_attachments, depth_attachment)

    def simple_framebuffer(self, size, components=4, samples=0, dtype="f1"):
        return Framebuffer(self, [self.renderbuffer(size, components, samples=samples, dtype=dtype)],
                           self.depth_renderbuffer(size, samples=samples))

    def texture(self, size, components, data=None, samples=0, alignment=1, dtype="f1", internal_format=None,
                renderbuffer=False):
        if internal_format is not None or renderbuffer:
            raise Error("texture: internal_format and renderbuffer are not supported by the emulator")
        return Texture(self, size, components, data, samples, alignment, dtype)

    def texture_cube(self, size, components, data=None, alignment=1, dtype="f1", internal_format=None):
        if internal_format is not None:
            raise Error("texture_cube: internal_format is not supported by the emulator")
        return TextureCube(self, size, components, data, alignment, dtype)

    def texture_array(self, size, components, data=None, alignment=1, dtype="f1"):
        return TextureArray(self, size, components, data, alignment, dtype)

    def texture3d(self, size, components, data=None, alignment=1, dtype="f1"):
        return Texture3D(self, size, components, data, alignment, dtype)

    def depth_texture(self, size, data=None, samples=0, alignment=4, renderbuffer=False):
        if renderbuffer:
            raise Error("depth_texture: renderbuffer=True is not supported by the emulator (use "
                        "ctx.depth_renderbuffer)")
        return DepthTexture(self, size, data, samples, alignment)

    def depth_texture_cube(self, size, data=None, alignment=4):
        return DepthTextureCube(self, size, data, alignment)

    def sampler(self, repeat_x=True, repeat_y=True, repeat_z=True, filter=None, anisotropy=1.0, compare_func="?",
                border_color=None, min_lod=-1000.0, max_lod=1000.0, texture=None):
        return Sampler(self, repeat_x, repeat_y, repeat_z, filter, anisotropy, compare_func, border_color, min_lod,
                       max_lod, texture)

    def clear_samplers(self, start=0, end=-1):
        """Unbinds the samplers of units start to end - 1 (end -1: to the last unit)."""
        end = MAX_TEXTURE_UNITS if end == -1 else end
        for unit in [u for u in self._samplers if start <= u < end]:
            del self._samplers[unit]

    def _bind_texture(self, unit, texture):
        self._textures[check_unit(unit, "texture.use")] = texture

    def _bind_sampler(self, unit, sampler):
        unit = check_unit(unit, "sampler.use")
        if sampler is None:
            self._samplers.pop(unit, None)
        else:
            self._samplers[unit] = sampler

    def _unbind_texture(self, texture):         # GL unbinds a deleted texture from every unit
        for unit in [u for u, t in self._textures.items() if t is texture]:
            del self._textures[unit]

    def _unbind_sampler(self, sampler):
        for unit in [u for u, s in self._samplers.items() if s is sampler]:
            del self._samplers[unit]

    def copy_framebuffer(self, dst, src):
        """moderngl's: each colour attachment of src into dst's of the same index (glBlitFramebuffer, NEAREST,
        COLOR | DEPTH) over the lower-left region the two share, unscaled; the depth too where both have one. A
        Texture dst receives src's first attachment (it must have src's size and be an 'f1' texture, which
        glCopyTexImage2D makes every destination)."""
        if not isinstance(src, Framebuffer):
            raise Error("copy_framebuffer: the src must be a Framebuffer")
        if isinstance(dst, Texture) and (dst.samples or src.samples):   # moderngl's messages
            raise Error("multisample texture targets are not accepted" if dst.samples else
                        "multisample framebuffer source with texture targets are not accepted")
        if isinstance(dst, Texture):
            if dst.dtype != "f1" or dst.size != src.size or not src.color_attachments:
                raise Error("copy_framebuffer: into a Texture the emulator copies only a framebuffer's first colour "
                            "attachment of the same size into an 'f1' texture (glCopyTexImage2D re-specifies "
                            f"the texture as 8-bit UNORM); got a {dst.components}-component {dst.dtype!r} "
                            f"texture of size {dst.size} and a framebuffer of size {src.size}")
            framebuffer_blit(src.color_attachments[0], dst, slice(0, src.height), slice(0, src.width))
            dst._changed()
            dst._touched()
            return
        if not isinstance(dst, Framebuffer):
            raise Error("copy_framebuffer: the dst must be a Framebuffer or Texture")
        if len(dst.color_attachments) != len(src.color_attachments):
            raise Error("copy_framebuffer: destination and source framebuffers have different number of color "
                        "attachments!")
        self._flushed()
        # glBlitFramebuffer obeys the scissor test, as the last use() or clear() left it (notes/llvmpipe-msaa.md
        # section 1)
        x0, y0, x1, y1 = _pixel_box(self._scissor_box, (min(src.width, dst.width), min(src.height, dst.height)))
        rows, cols = slice(y0, y1), slice(x0, x1)
        for source, destination in zip(src.color_attachments, dst.color_attachments):
            framebuffer_blit(source, destination, rows, cols)
        if src.depth_attachment is not None and dst.depth_attachment is not None:
            blit_depth(src.depth_attachment, dst.depth_attachment, rows, cols, self._scissor_box is not None)
        dst._written()

    def clear(self, red=0.0, green=0.0, blue=0.0, alpha=0.0, depth=1.0, viewport=None, color=None):
        """Clears the bound framebuffer (moderngl's ctx.clear clears GL's bound one, whatever ctx.fbo says)."""
        if self._bound is None:
            raise Error("ctx.clear: no framebuffer is bound (call fbo.use())")
        self._bound.clear(red, green, blue, alpha, depth, viewport=viewport, color=color)

    def finish(self):
        self._flushed()

    def _flushed(self):
        """llvmpipe's scene was flushed (a read-back, finish), or a clear drew a quad: the next draw computes its
        draw regions again."""
        self._regions_of = None

    def release(self):
        pass

    # -- drawing
    def _blend_state(self):
        key = (self._blend_func, self._blend_equation)
        state = self._blend_states.get(key)
        if state is None:
            state = self._blend_states[key] = blending.blend_state(*key)
        return state

    def pixel_history(self, x, y, framebuffer=None):
        """The fragments that reached pixel (x, y) (GL window coordinates) in draw order, as dicts
        (pipeline/history.py); with `framebuffer`, only those of draws into it. The context must have been made
        with create_context(history=[..., (x, y), ...])."""
        if self._history is None:
            raise Error("pixel_history: this context records no pixel history (create_context(history=[(x, y), "
                        "...]) names the pixels to record)")
        return self._history.of(x, y, framebuffer)

    def _draw(self, vao, mode, vertices, first, instances):
        fbo = self._bound
        if fbo is None:
            raise Error("render: no framebuffer is bound (call fbo.use())")
        recording = None if self._history is None else self._history.next_draw(vao.program._linked, fbo)
        if vertices == 0 or instances == 0:
            return
        if self._flags & RASTERIZER_DISCARD:
            return
        has_depth = fbo.depth_attachment is not None
        depth_range = _depth_range(self._depth_clamp_range)
        primitive = primitive_assembly.primitive_of(mode)
        wireframe = self._wireframe and primitive == constants.TRIANGLES
        if wireframe:                        # the edges, drawn as lines
            primitive = constants.LINES
        points = primitive == constants.POINTS
        program_point_size = bool(self._flags & constants.PROGRAM_POINT_SIZE)
        regions = (id(fbo), tuple(fbo.viewport), self._scissor_box)
        if regions != self._regions_of:
            self._regions_of, self._regions_clip_to_viewport = regions, program_point_size
        if points and program_point_size and self._point_size > WIDE_POINT_THRESHOLD:
            raise Error(f"render: ctx.point_size {self._point_size} over {WIDE_POINT_THRESHOLD:g} with "
                        "PROGRAM_POINT_SIZE: llvmpipe then draws points as the draw module's wide-point triangles, "
                        "which the emulator does not")
        if not points and any(v.name == "gl_PointCoord" for v in vao.program._linked.fragment.inputs):
            raise Error("render: the fragment shader reads gl_PointCoord, which GL defines for points only "
                        "(render(moderngl.POINTS))")
        multisampling = multisample.SINGLE if not fbo.samples else \
            multisample.PER_SAMPLE if self._multisample else multisample.PIXEL_ON_SAMPLES
        if multisampling == multisample.PER_SAMPLE and primitive != constants.TRIANGLES:
            raise Error(f"render: {'wireframe ' if wireframe else ''}{'points' if points else 'lines'} into a "
                        "multisampled framebuffer with ctx.multisample on are not supported by the emulator "
                        "(llvmpipe draws them with rules of their own, notes/llvmpipe-msaa.md section 11)")
        scissor = _pixel_box(self._scissor_box, fbo.size)
        if primitive != constants.TRIANGLES and self._regions_clip_to_viewport:  # (triangles never pass it)
            scissor = _within_viewport(scissor, fbo.viewport)
        state = PipelineState(
            viewport=tuple(fbo.viewport),
            depth_range=depth_range,
            depth_bounds=_depth_bounds(fbo.viewport, depth_range) if self._depth_clamp_range else _NO_DEPTH_CLAMP,
            clip_planes=clipping.XY_PLANES if self._depth_clamp_range else clipping.ALL_PLANES,
            first_provoking=self._provoking_vertex == constants.FIRST_VERTEX_CONVENTION,
            cull_mode=_CULL_FACES[self.cull_face] if self._flags & CULL_FACE else culling.CULL_NONE,
            front_is_ccw=self.front_face == "ccw",
            depth_test=bool(self._flags & DEPTH_TEST) and has_depth,
            depth_function=depth_test.FUNCTIONS[self._depth_func],
            depth_write=self._depth_mask,
            color_write_masks=np.array([output_merge.write_mask(mask)
                                        for mask in self._color_masks[:len(fbo.color_attachments)]], np.uint32),
            # GL_POINTS get no offset; a line adds the offset slot, which its setup leaves 0 (fragment_loop)
            polygon_offset=primitive == constants.LINES or (self._polygon_offset != (0.0, 0.0) and not points),
            offset_units=interpolation.depth_offset_units(self._polygon_offset[1]),
            offset_factor=np.float32(self._polygon_offset[0]),
            scissor=scissor,
            point_size=np.float32(self._point_size if program_point_size else min(max(self._point_size, 0.0), 255.0)),
            per_vertex_point_size=program_point_size and vao.program._linked.vertex.writes_point_size,
            line_width=fixed_line_width(self._line_width),
            wireframe=wireframe,
            wireframe_offset=wireframe and self._polygon_offset != (0.0, 0.0),
            blending=bool(self._flags & BLEND) and bool(fbo.color_attachments),
            blend_state=self._blend_state(),
            multisampling=multisampling)
        depth = fbo.depth_attachment.array.reshape(fbo.height, -1) if has_depth else np.zeros((1, 1), np.uint32)
        layout = fbo.layout
        colors = tuple(target.kernel_view(a.array) for target, a in zip(layout, fbo.color_attachments))
        program = vao.program
        _check_outputs(program, layout, state)
        try:
            plans = vao._plans(mode, vertices, first, instances, state.first_provoking)
            kernels, uniforms = program._kernels_for(layout, primitive, *state.kernel_key()), program._draw_uniforms()
            first_primitive = 0
            for plan in plans:
                if recording is not None:
                    draw_triangles_recorded(kernels, plan, uniforms, colors, fbo.size, depth, state, recording,
                                            first_primitive)
                    first_primitive += plan.n_triangles
                elif self.stage_times is None:
                    draw_triangles(kernels, plan, uniforms, colors, fbo.size, depth, state)
                else:
                    draw_triangles_timed(kernels, plan, uniforms, colors, fbo.size, depth, state, self.stage_times)
        except DrawError as error:
            raise Error(f"render: {error}") from None
        finally:
            fbo._written()


_NO_DEPTH_CLAMP = (np.float32(0.0), np.float32(1.0))


def _within_viewport(box, viewport_box):
    """A pixel box within llvmpipe's viewport rectangle (lp_setup.c: x0 = (int)(tx - sx + 0.499f), x1 =
    (int)(2 sx + (tx - sx) - 0.501f), ends included, in float32)."""
    scale, translate = viewport_transform_constants(tuple(viewport_box))
    bounds = []
    for axis in (0, 1):
        s, t = abs(scale[axis]), translate[axis]
        low = int(np.float32(t - s) + np.float32(0.499))
        high = int(np.float32(s * np.float32(2.0)) + np.float32(t - s) - np.float32(0.501))
        bounds.append((low, high + 1))
    (x0, x1), (y0, y1) = bounds
    return np.array([max(box[0], x0), max(box[1], y0), min(box[2], x1), min(box[3], y1)], np.int32)


def _depth_range(clamp_range):
    """glDepthRange as Mesa stores it: each end saturated to [0, 1] in double, kept as a float32
    (main/viewport.c); (0, 1) without moderngl's depth_clamp_range."""
    if clamp_range is None:
        return (0.0, 1.0)
    return tuple(float(np.float32(min(max(v, 0.0), 1.0))) for v in clamp_range)


def _depth_bounds(viewport_box, depth_range):
    """The depth clamp's ends: translate_z -/+ scale_z in float32, sorted (util_viewport_zmin_zmax), which
    is not always (near, far) (notes/llvmpipe-depth-state.md section 4)."""
    scale, translate = viewport_transform_constants(tuple(viewport_box), depth_range)
    ends = translate[2] - scale[2], translate[2] + scale[2]
    return min(ends), max(ends)


def _check_outputs(program, layout, state):
    """The fragment shader's outputs fit the framebuffer's attachments: an output's kind (float, int, uint)
    is its attachment's (GL leaves a mismatch undefined), every attachment that may be written has an output
    (GL leaves it undefined: llvmpipe writes stack garbage)."""
    outputs = program._linked.fragment.colours
    for i, target in enumerate(layout):
        if i >= len(outputs):
            if state.color_write_masks[i]:
                raise Error(f"render: colour attachment {i} ({target}) has no fragment shader output at location {i} "
                            f"(the shader writes {', '.join(v.name for v in outputs)}); GL leaves it undefined. "
                            f"Give the shader an output for it, or turn its colour mask off")
            continue
        kind = component_type(outputs[i].type)
        if kind != target.output_kind:
            raise Error(f"render: output {outputs[i].name!r} is {outputs[i].type}, but colour attachment {i} is "
                        f"{target}: it takes a {target.output_kind} output (GL leaves a mismatch undefined)")


def _pixel_box(scissor, size):
    """The pixels a draw may write, (x0, y0, x1, y1) with x1 and y1 excluded: the framebuffer, within the
    scissor box if the test is on."""
    width, height = size
    if scissor is None:
        return np.array([0, 0, width, height], np.int32)
    x, y, w, h = scissor
    return np.array([min(max(x, 0), width), min(max(y, 0), height), min(max(x + w, 0), width),
                     min(max(y + h, 0), height)], np.int32)


def _drawn_flags(flags, what):
    """The flags, if the emulator draws what each one enables."""
    flags = int(flags)
    unknown = flags & ~(BLEND | DEPTH_TEST | CULL_FACE | RASTERIZER_DISCARD | constants.PROGRAM_POINT_SIZE)
    if unknown:
        raise Error(f"ctx.{what}: unknown flag bits {unknown:#x} (moderngl's flags: {', '.join(constants.FLAGS)})")
    return flags


class _NoIncludes(dict):
    """ctx.includes: empty, and refusing entries (Python shaders have no #include to use them)."""

    def _refuse(self, *args, **kwargs):
        raise Error("ctx.includes: Python shaders have no #include, so the emulator does not support includes")

    __setitem__ = update = setdefault = __ior__ = _refuse


def create_context(debug=False, stage_timing=False, history=None):
    """A new emulator context. debug=True runs shaders and stage loops as plain Python (slow, steppable);
    stage_timing=True compiles the stage-timing variants of the loops and sums each stage's time in
    ctx.stage_times (pipeline.draw.STAGES; the draws are slower); history=[(x, y), ...] records every fragment
    that reaches those pixels, for ctx.pixel_history(x, y) (pipeline/history.py; the draws are slower)."""
    return Context(debug=debug, stage_timing=stage_timing, history=history)


def check_unit(unit, what):
    if not isinstance(unit, (int, np.integer)) or not 0 <= unit < MAX_TEXTURE_UNITS:
        raise Error(f"{what}: texture unit {unit!r} is not one of 0 to {MAX_TEXTURE_UNITS - 1}")
    return int(unit)


# moderngl 5.9+ has the constants on the context too: ctx.TRIANGLES, ctx.DEPTH_TEST, ctx.LINEAR
for _name in constants.FLAGS + constants.MODES + constants.FILTERS + constants.BLENDING:
    setattr(Context, _name, getattr(constants, _name))
