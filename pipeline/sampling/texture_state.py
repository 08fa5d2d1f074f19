"""The run-time description of the texture a sampler uniform reads, declared once: what sampling.binding
packs and the sampling functions read. It is two small arrays beside the texels, so a change of filter,
wrap mode or texture needs no new kernel (the fields are run-time arguments, state.py's rule):

  ints:   the fields below, then for each level from LEVEL_TABLE on: its offset in the texels, width, height,
          depth (a cube's 6 faces, an array's layers, a 3D texture's slices; 1 in 2D)
  floats: the fields below

Codes are the emulator's own, not GL's enums. An incomplete texture is read as Mesa reads it, through a 1x1
texture of its own (sampling.binding), so every view is a texture's."""
from collections import namedtuple

TextureView = namedtuple("TextureView", "texels ints floats")
TextureView.__doc__ = """A 2D sampler's value while a shader runs, in both modes: the texels of every level
(sampling.texel_formats) and the int and float fields below."""
# the other targets' views: the same fields, a class of their own, from which the texture functions choose
# their target when Numba compiles them (shading/textures.py)
CubeView = namedtuple("CubeView", TextureView._fields)
ArrayView = namedtuple("ArrayView", TextureView._fields)
VolumeView = namedtuple("VolumeView", TextureView._fields)
ShadowView = namedtuple("ShadowView", TextureView._fields)
MultisampleView = namedtuple("MultisampleView", TextureView._fields)    # the samples as the layers of one level
VIEWS = {"2D": TextureView, "cube": CubeView, "array": ArrayView, "3D": VolumeView, "shadow": ShadowView,
         "ms": MultisampleView}
# the int fields
(TARGET,          # TEXTURE_2D, TEXTURE_CUBE, TEXTURE_2D_ARRAY, TEXTURE_3D or TEXTURE_2D_MULTISAMPLE
 FORMAT,          # texel_formats.UNORM8, FLOAT, INT, UINT or DEPTH24
 LEVELS,          # levels held in the texels
 BASE_LEVEL,      # the levels a lookup may choose, base to last (GL_TEXTURE_BASE_LEVEL, clamped max level)
 LAST_LEVEL,
 WRAP_S, WRAP_T, WRAP_R,   # REPEAT, CLAMP_TO_EDGE, CLAMP_TO_BORDER, MIRRORED_REPEAT (R: 3D textures only)
 MIN_FILTER,      # NEAREST or LINEAR: within a level, when minifying
 MAG_FILTER,      # NEAREST or LINEAR, when magnifying
 MIP_FILTER,      # MIP_NONE, MIP_NEAREST or MIP_LINEAR: between levels
 EIGHT_BIT,       # 1: llvmpipe's 8-bit (AoS) path filters this texture, else its float (SoA) path
 COMPARE,         # a depth texture's comparison (NO_COMPARE, or NEVER to ALWAYS) for shadow samplers
 SWIZZLE_R, SWIZZLE_G, SWIZZLE_B, SWIZZLE_A,   # per channel of the result: a texel channel 0-3, ZERO or ONE
 BORDER_BITS_R, BORDER_BITS_G, BORDER_BITS_B, BORDER_BITS_A,   # an integer texture's border colour
 # the sampler's lod state as llvmpipe derives it (lp_sampler_static_sampler_state, lp_bld_sample.c:205-234),
 # all 0 when no lod is computed (mip filter NONE and the same min and mag filters): 1 if MIN_LOD == MAX_LOD
 # (every lookup then has lod MIN_LOD), else whether MIN_LOD > 0 and whether MAX_LOD < 15 clamp the lod
 MIN_MAX_LOD_EQUAL, APPLY_MIN_LOD, APPLY_MAX_LOD,
 LEVEL_TABLE) = range(25)
LEVEL_FIELDS = 4                     # per level: offset, width, height, depth (layers, faces, slices)

# the float fields
(BORDER_R, BORDER_G, BORDER_B, BORDER_A,   # a float texture's border colour, as llvmpipe converts it
 MIN_LOD, MAX_LOD,                         # as Mesa stores them: max(GL min lod, 0) and the GL max lod
 LOD_BIAS,                                 # the sampler's lod bias (quantised to 1/256 by Mesa)
 FLOAT_FIELDS) = range(8)

NEAREST, LINEAR = 0, 1
MIP_NONE, MIP_NEAREST, MIP_LINEAR = 0, 1, 2
REPEAT, CLAMP_TO_EDGE, CLAMP_TO_BORDER, MIRRORED_REPEAT = range(4)
ZERO, ONE = 4, 5                     # swizzle sources beside the texel's channels
TEXTURE_2D, TEXTURE_CUBE, TEXTURE_2D_ARRAY, TEXTURE_3D, TEXTURE_2D_MULTISAMPLE = range(5)
# GL's comparison functions in the order of their enums (GL_NEVER + k); NO_COMPARE: the texture is read as
# it is (GL_TEXTURE_COMPARE_MODE GL_NONE)
NO_COMPARE, NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS = range(9)
CUBE_FACES = 6                       # +X, -X, +Y, -Y, +Z, -Z: GL_TEXTURE_CUBE_MAP_POSITIVE_X + face
