"""moderngl.Context's counterpart: fixed-function state and the factories of the other objects."""
import numpy as np

from ..draw import draw_triangles, draw_triangles_timed
from ..fragment import blending, depth_test, output_merge
from ..geometry import clipping, culling
from ..geometry.viewport import viewport_transform_constants
from ..shading.types import component_type
from ..raster import interpolation
from ..geometry.vertex_fetch import DrawError
from ..state import PipelineState
from . import constants
from .buffer import Buffer
from .constants import BLEND, CULL_FACE, DEPTH_TEST, MAX_TEXTURE_UNITS, NOTHING, RASTERIZER_DISCARD
from .depth_texture import DepthTexture
from .depth_texture_cube import DepthTextureCube
from .errors import Error
from .framebuffer import MAX_COLOR_ATTACHMENTS, Framebuffer
from .framebuffer import blit as framebuffer_blit
from .program import Program
from .renderbuffer import Renderbuffer
from .sampler import Sampler
from .strict import StrictAttributes, not_drawn_yet
from .texture import Texture
from .texture_3d import Texture3D
from .texture_array import TextureArray
from .texture_cube import TextureCube
from .vertex_array import VertexArray, detect_format

_CULL_FACES = {"back": culling.CULL_BACK, "front": culling.CULL_FRONT,
               "front_and_back": culling.CULL_FRONT_AND_BACK}


class Context(StrictAttributes):
    """The emulator's context (pipeline.create_context())."""

    # moderngl's plain settings: point_size acts on points only, line_width on lines, multisample on
    # multisampled buffers, which the emulator refuses; the others
    _PUBLIC = ("debug", "stage_times", "fbo", "cull_face", "front_face", "info", "version_code", "extra",
               "point_size", "line_width", "multisample", "patch_vertices", "gc_mode", "includes")
    wireframe = not_drawn_yet("ctx", "wireframe", False, "wireframe drawing")

    def __init__(self, debug=False, stage_timing=False):
        self.debug = debug
        self.stage_times = {} if stage_timing else None   # seconds per draw.STAGES, summed over the draws
        self.fbo = None
        self._color_masks = [(True,) * 4] * MAX_COLOR_ATTACHMENTS  # GL's, per draw buffer: see Framebuffer.use
        self._flags = NOTHING
        self.cull_face = "back"
        self.front_face = "ccw"
        self._depth_func = "<"
        self.info = {"GL_RENDERER": "pipeline emulator (CPU, Numba)", "GL_VENDOR": "pipeline",
                     "GL_VERSION": "3.3 emulated"}
        self.version_code = 330
        self._scissor_box = None  # GL's scissor test: None (off) or (x, y, width, height), as Framebuffer sets it
        self._textures = {}     # texture unit -> the Texture bound to it (texture.use)
        self._samplers = {}     # texture unit -> the Sampler bound to it (sampler.use), overriding its state
        self.extra = None
        self._polygon_offset = (0.0, 0.0)
        self._provoking_vertex = constants.LAST_VERTEX_CONVENTION
        self._depth_clamp_range = None
        self._blend_func = constants.DEFAULT_BLENDING * 2              # moderngl sets it at creation (moderngl.cpp)
        self._blend_equation = (constants.FUNC_ADD,) * 2
        self.point_size, self.line_width, self.multisample, self.patch_vertices = 1.0, 1.0, True, 3
        self.gc_mode, self.includes = None, {}

    # -- state
    def enable(self, flags):
        self._flags |= _drawn_flags(flags, "enable")

    def disable(self, flags):
        self._flags &= ~flags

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
        return self.fbo.scissor if self.fbo is not None else None

    @scissor.setter
    def scissor(self, value):
        if self.fbo is None:
            raise Error("scissor: no framebuffer is bound (call fbo.use())")
        self.fbo.scissor = value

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

    def texture(self, size, components, data=None, *, samples=0, alignment=1, dtype="f1", internal_format=None,
                renderbuffer=False):
        if internal_format is not None or renderbuffer:
            raise Error("texture: internal_format and renderbuffer are not supported by the emulator")
        return Texture(self, size, components, data, samples, alignment, dtype)

    def texture_cube(self, size, components, data=None, *, alignment=1, dtype="f1", internal_format=None):
        if internal_format is not None:
            raise Error("texture_cube: internal_format is not supported by the emulator")
        return TextureCube(self, size, components, data, alignment, dtype)

    def texture_array(self, size, components, data=None, *, alignment=1, dtype="f1"):
        return TextureArray(self, size, components, data, alignment, dtype)

    def texture3d(self, size, components, data=None, *, alignment=1, dtype="f1"):
        return Texture3D(self, size, components, data, alignment, dtype)

    def depth_texture(self, size, data=None, *, samples=0, alignment=4, renderbuffer=False):
        if renderbuffer:
            raise Error("depth_texture: renderbuffer=True is not supported by the emulator (use "
                        "ctx.depth_renderbuffer)")
        return DepthTexture(self, size, data, samples, alignment)

    def depth_texture_cube(self, size, data=None, *, alignment=4):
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
        if isinstance(dst, Texture):
            if dst.dtype != "f1" or dst.size != src.size or not src.color_attachments:
                raise Error("copy_framebuffer: into a Texture the emulator copies only a framebuffer's first colour "
                            "attachment of the same size into an 'f1' texture (glCopyTexImage2D re-specifies "
                            f"the texture as 8-bit UNORM); got a {dst.components}-component {dst.dtype!r} "
                            f"texture of size {dst.size} and a framebuffer of size {src.size}")
            framebuffer_blit(src.color_attachments[0], dst, *src.size)
            dst._changed()
            dst._touched()
            return
        if not isinstance(dst, Framebuffer):
            raise Error("copy_framebuffer: the dst must be a Framebuffer or Texture")
        if len(dst.color_attachments) != len(src.color_attachments):
            raise Error("copy_framebuffer: destination and source framebuffers have different number of color "
                        "attachments!")
        width, height = min(src.width, dst.width), min(src.height, dst.height)
        for source, destination in zip(src.color_attachments, dst.color_attachments):
            framebuffer_blit(source, destination, width, height)
        if src.depth_attachment is not None and dst.depth_attachment is not None:
            dst.depth_attachment.array[:height, :width] = src.depth_attachment.array[:height, :width]
        dst._written()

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
        if vertices == 0 or instances == 0:
            return
        if self._flags & RASTERIZER_DISCARD:
            return
        if self.cull_face not in _CULL_FACES:
            raise Error(f"cull_face must be 'back', 'front' or 'front_and_back', not {self.cull_face!r}")
        if self.front_face not in ("ccw", "cw"):
            raise Error(f"front_face must be 'ccw' or 'cw', not {self.front_face!r}")
        has_depth = fbo.depth_attachment is not None
        depth_range = _depth_range(self._depth_clamp_range)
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
            depth_write=bool(fbo.depth_mask),
            color_write_masks=np.array([output_merge.write_mask(mask)
                                        for mask in self._color_masks[:len(fbo.color_attachments)]], np.uint32),
            polygon_offset=self._polygon_offset != (0.0, 0.0),
            offset_units=interpolation.depth_offset_units(self._polygon_offset[1]),
            offset_factor=np.float32(self._polygon_offset[0]),
            scissor=_pixel_box(self._scissor_box, fbo.size),
            blending=bool(self._flags & BLEND) and bool(fbo.color_attachments),
            blend_state=blending.blend_state(self._blend_func, self._blend_equation))
        depth = fbo.depth_attachment.array if has_depth else np.zeros((1, 1), np.uint32)
        layout = fbo.layout
        colors = tuple(target.kernel_view(a.array) for target, a in zip(layout, fbo.color_attachments))
        program = vao.program
        _check_outputs(program, layout, state)
        try:
            plan = vao._plan(mode, vertices, first, instances, state.first_provoking)
            arguments = (program._kernels_for(layout), plan, program._draw_uniforms(), colors, fbo.size, depth,
                         state)
            if self.stage_times is None:
                draw_triangles(*arguments)
            else:
                draw_triangles_timed(*arguments, self.stage_times)
        except DrawError as error:
            raise Error(f"render: {error}") from None
        finally:
            fbo._written()


_NO_DEPTH_CLAMP = (np.float32(0.0), np.float32(1.0))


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
    (GL leaves it undefined: llvmpipe writes stack garbage), and blending is drawn as llvmpipe draws it."""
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
        if state.blending and target.output_kind == "float" and not target.blends:
            raise Error(f"render: blending into colour attachment {i}, {target}, is not supported by the emulator "
                        "yet (RGBA8 and RGBA32F are)")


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
    """The flags, if the emulator draws what each one enables (PROGRAM_POINT_SIZE acts on points only, which
    the emulator refuses)."""
    flags = int(flags)
    unknown = flags & ~(BLEND | DEPTH_TEST | CULL_FACE | RASTERIZER_DISCARD | constants.PROGRAM_POINT_SIZE)
    if unknown:
        raise Error(f"ctx.{what}: unknown flag bits {unknown:#x} (moderngl's flags: {', '.join(constants.FLAGS)})")
    return flags


def create_context(debug=False, stage_timing=False):
    """A new emulator context. debug=True runs shaders and stage loops as plain Python (slow, steppable);
    stage_timing=True compiles the stage-timing variants of the loops and sums each stage's time in
    ctx.stage_times (pipeline.draw.STAGES; the draws are slower)."""
    return Context(debug=debug, stage_timing=stage_timing)


def check_unit(unit, what):
    if not isinstance(unit, (int, np.integer)) or not 0 <= unit < MAX_TEXTURE_UNITS:
        raise Error(f"{what}: texture unit {unit!r} is not one of 0 to {MAX_TEXTURE_UNITS - 1}")
    return int(unit)


# moderngl 5.9+ has the constants on the context too: ctx.TRIANGLES, ctx.DEPTH_TEST, ctx.LINEAR
for _name in constants.FLAGS + constants.MODES + constants.FILTERS + constants.BLENDING:
    setattr(Context, _name, getattr(constants, _name))
