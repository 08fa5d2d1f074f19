"""The texture lookup functions (GLSL 3.30 section 8.7): textureSize, texelFetch, texture, textureProj,
textureLod and textureGrad on every sampler type. texture() in a vertex shader has level of detail 0; in a
fragment shader, which then runs over 2x2 quads (compiler/quads.py), quad_rho2 and quad_texture compute it from
the quad.

A sampler's value is the view of the texture on its unit (sampling.binding), whose class names its target
(sampling.texture_state.VIEWS). Each function here has one implementation per target, plain Python that Numba
compiles unchanged; the function chooses it by the sampler's class (in Numba, when it compiles). The
arithmetic is pipeline.sampling's, llvmpipe's."""
import inspect

import numpy as np
from numba.core import types
from numba.extending import overload, register_jitable

from ..sampling import cube_map, depth_compare, float_path, lod
from ..sampling import texture_state as ts
from ..sampling.filtering import CUBES, IMAGES, SHADOWS, VOLUMES, integer_lookup
from ..sampling.texel_fetch import level_depth, level_size, texel_index
from ..shading.integer import int_of_float, int_wrap
from ..shading.llvmpipe_math import _rint
from .types import _ONE, ivec2, ivec3, ivec4, uvec4, vec2, vec3, vec4

_ZERO = np.float32(0.0)
# each target's lookups as module globals, which Numba resolves when it compiles
image_lookup, image_implicit, image_biased, image_gradient = IMAGES
volume_lookup, volume_implicit, volume_biased, volume_gradient = VOLUMES
cube_lookup, cube_implicit, cube_biased, cube_gradient = CUBES
shadow_lookup, shadow_implicit, shadow_biased, shadow_gradient = SHADOWS
_TARGET_OF_VIEW = {view: target for target, view in ts.VIEWS.items()}


def _python_target(view):
    target = _TARGET_OF_VIEW[type(view)]
    return target if target != "2D" or view.texels.dtype == np.float32 else "2D integer"


def _numba_target(view):
    target = _TARGET_OF_VIEW[view.instance_class]
    return target if target != "2D" or view[0].dtype == types.float32 else "2D integer"


def _by_target(name, doc, implementations):
    """The public function `name`: implementations[target of its first argument, the sampler](...)."""
    parameters = ", ".join(inspect.signature(next(iter(implementations.values()))).parameters)
    namespace = {"implementations": implementations, "python_target": _python_target,
                 "numba_target": _numba_target}
    exec(f"def {name}({parameters}):\n"
         f"    return implementations[python_target(sampler)]({parameters})\n"
         f"def typer({parameters}):\n"
         f"    return implementations.get(numba_target(sampler))\n", namespace)
    public = namespace[name]
    public.__doc__ = doc
    overload(public)(namespace["typer"])
    return public


# -- the result: the gvec4 of the sampler's type with the texture's swizzle
def _gvec4(make, zero, one):
    @register_jitable
    def choose(ints, k, channels):
        source = ints[ts.SWIZZLE_R + k]
        return channels[source] if source < 4 else zero if source == ts.ZERO else one

    def implementation(view, r, g, b, a, inside=True):
        ints = view.ints
        channels = (r, g, b, a) if inside else (zero, zero, zero, zero)
        return make(choose(ints, 0, channels), choose(ints, 1, channels), choose(ints, 2, channels),
                    choose(ints, 3, channels))
    return implementation


_GVEC4 = {np.float32: (vec4, np.float32(0.0), np.float32(1.0)), np.int32: (ivec4, np.int64(0), np.int64(1)),
          np.uint32: (uvec4, np.int64(0), np.int64(1))}


def gvec4(view, r, g, b, a, inside=True):
    """The lookup's result as the sampler's type gives it (vec4, ivec4 or uvec4), its channels chosen by the
    texture's swizzle (which gives a missing alpha 1); zero channels where not `inside` the texture."""
    return _gvec4(*_GVEC4[view.texels.dtype.type])(view, r, g, b, a, inside)


@overload(gvec4)
def _gvec4_overload(view, r, g, b, a, inside=True):
    return _gvec4(*_GVEC4[{types.float32: np.float32, types.int32: np.int32,
                           types.uint32: np.uint32}[view[0].dtype]])


@register_jitable
def _rgba(view, channels):
    r, g, b, a = channels
    return gvec4(view, r, g, b, a)


# -- the coordinates each target's lookups take (sampling.filtering's `where`)
@register_jitable
def _layer(ints, r):
    """An array's layer: clamp(round half to even(r), 0, layers - 1); NaN and infinities give 0
    (lp_bld_sample.c lp_build_layer_coord)."""
    return max(min(int_of_float(_rint(r)), level_depth(ints, 0) - 1), 0)


@register_jitable
def _on_face(ints, p, explicit_lod):
    face, (sc, tc), ma = cube_map.face_of(p.x, p.y, p.z)
    s, t = cube_map.face_coordinates(sc, tc, ma, cube_map.needs_derivatives(ints, explicit_lod))
    return face, s, t


def offset_of(offset):
    """A lookup's texel offset as ints: an ivec2's or ivec3's components, or zeros for the 0 that the lookups
    without one pass (GLSL 3.30 section 8.7's *Offset functions; a constant expression, typecheck.py)."""
    if isinstance(offset, int):
        return 0, 0, 0
    return offset.x, offset.y, offset.z if isinstance(offset, ivec3) else 0


@overload(offset_of)
def _offset_of_overload(offset):
    if isinstance(offset, types.Integer):
        return lambda offset: (0, 0, 0)
    if offset.n == 3:
        return lambda offset: (np.int64(offset.x), np.int64(offset.y), np.int64(offset.z))
    return lambda offset: (np.int64(offset.x), np.int64(offset.y), np.int64(0))


@register_jitable
def _image_where(sampler, p, offset):
    offset_s, offset_t, _ = offset_of(offset)
    return p.x, p.y, 0, offset_s, offset_t


@register_jitable
def _array_where(sampler, p, offset):
    offset_s, offset_t, _ = offset_of(offset)          # never one for the layer
    return p.x, p.y, _layer(sampler.ints, p.z), offset_s, offset_t


@register_jitable
def _volume_where(sampler, p, offset):
    offset_s, offset_t, offset_r = offset_of(offset)
    return p.x, p.y, p.z, offset_s, offset_t, offset_r


@register_jitable
def _shadow_where(sampler, p, offset):
    offset_s, offset_t, _ = offset_of(offset)
    return p.x, p.y, depth_compare.clamped_reference(p.z), offset_s, offset_t


@register_jitable
def _integer(sampler, p, offset):
    offset_s, offset_t, _ = offset_of(offset)
    return _rgba(sampler, integer_lookup(sampler, p.x, p.y, offset_s, offset_t))


# -- textureSize and texelFetch
def _size2(sampler, lod):
    width, height, _ = level_size(sampler.ints, lod)
    return ivec2(width, height)


def _size3(sampler, lod):
    width, height, depth = level_size(sampler.ints, lod)
    return ivec3(width, height, depth)


_texture_size = _by_target("_texture_size", "textureSize with its level given.",
                           {"2D": _size2, "2D integer": _size2, "cube": _size2, "shadow": _size2, "array": _size3,
                            "3D": _size3, "ms": _size2})


def textureSize(sampler, lod=0):
    """The size of level lod (from the base level) of the sampler's texture; an array's layers, a 3D texture's
    depth third. A multisampled texture's has no lod."""
    return _texture_size(sampler, lod)


@overload(textureSize)
def _textureSize(sampler, lod=0):
    return lambda sampler, lod=0: _texture_size(sampler, lod)


def _stored(view, value):
    """A fetched texel channel as the shader reads it: a float texture's decoded (float_path.decode), an
    integer one's as it is."""
    return float_path.decode(view.ints, value) if view.texels.dtype == np.float32 else value


@overload(_stored)
def _stored_overload(view, value):
    if view[0].dtype == types.float32:
        return lambda view, value: float_path.decode(view.ints, value)
    return lambda view, value: np.int64(value)


@register_jitable
def _fetch(sampler, x, y, z, lod):
    index = texel_index(sampler.ints, x, y, z, lod)
    at = max(index, 0)
    texels = sampler.texels
    return gvec4(sampler, _stored(sampler, texels[at]), _stored(sampler, texels[at + 1]),
                 _stored(sampler, texels[at + 2]), _stored(sampler, texels[at + 3]), index >= 0)


def _fetch2(sampler, p, lod, offset):
    """The offset added with int32 wrap-around before the bounds test (lp_build_fetch_texel)."""
    offset_x, offset_y, _ = offset_of(offset)
    return _fetch(sampler, int_wrap(p.x + offset_x), int_wrap(p.y + offset_y), 0, lod)


def _fetch_layer(sampler, p, lod, offset):
    offset_x, offset_y, _ = offset_of(offset)
    return _fetch(sampler, int_wrap(p.x + offset_x), int_wrap(p.y + offset_y), p.z, lod)


def _fetch_sample(sampler, p, lod, offset):
    """Sample `lod` of pixel p of a multisampled texture (its samples are the view's layers): zeros outside
    the texture or its samples (measured, notes/llvmpipe-msaa.md section 8)."""
    return _fetch(sampler, p.x, p.y, lod, 0)


def _fetch3(sampler, p, lod, offset):
    offset_x, offset_y, offset_z = offset_of(offset)
    return _fetch(sampler, int_wrap(p.x + offset_x), int_wrap(p.y + offset_y), int_wrap(p.z + offset_z), lod)


texelFetchOffset = _by_target("texelFetchOffset", "Texel p + offset of level lod, unfiltered; zeros outside the "
                              "level (llvmpipe's bounds check), and outside an array's layers (which take no "
                              "offset).", {"2D": _fetch2, "2D integer": _fetch2, "array": _fetch_layer,
                                           "3D": _fetch3, "ms": _fetch_sample})


def texelFetch(sampler, p, lod):
    """Texel p of level lod, unfiltered; zeros outside the level, and outside an array's layers. Of a
    sampler2DMS: sample `lod` of pixel p."""
    return texelFetchOffset(sampler, p, lod, 0)


# -- lookups with an explicit level of detail: textureLod, and texture() in a vertex shader (lod 0)
def _image_lod(sampler, p, lod, offset):
    return _rgba(sampler, image_lookup(sampler, _image_where(sampler, p, offset), lod, True))


def _integer_lod(sampler, p, lod, offset):
    return _integer(sampler, p, offset)


def _array_lod(sampler, p, lod, offset):
    return _rgba(sampler, image_lookup(sampler, _array_where(sampler, p, offset), lod, True))


def _volume_lod(sampler, p, lod, offset):
    return _rgba(sampler, volume_lookup(sampler, _volume_where(sampler, p, offset), lod, True))


def _cube_lod(sampler, p, lod, offset):
    return _rgba(sampler, cube_lookup(sampler, _on_face(sampler.ints, p, True), lod, True))


def _shadow_lod(sampler, p, lod, offset):
    return shadow_lookup(sampler, _shadow_where(sampler, p, offset), lod, True)[0]


textureLodOffset = _by_target("textureLodOffset", "The texture filtered at p with level of detail lod and a texel "
                              "offset (in texels of each level read); a shadow sampler's comparison there.",
                              {"2D": _image_lod, "2D integer": _integer_lod, "array": _array_lod,
                               "3D": _volume_lod, "cube": _cube_lod, "shadow": _shadow_lod})


def textureLod(sampler, p, lod):
    """The texture filtered at p with level of detail lod; a shadow sampler's comparison there."""
    return textureLodOffset(sampler, p, lod, 0)


def textureOffset(sampler, p, offset):
    """texture() with a texel offset. In a vertex shader the level of detail is 0 (GLSL 3.30 section 8.7);
    compiler/quads.py rewrites it in a fragment shader."""
    return textureLodOffset(sampler, p, _ZERO, offset)


def texture(sampler, p):
    """The texture filtered at p (a shadow sampler: p's last coordinate compared with it). In a vertex shader
    the level of detail is 0 (GLSL 3.30 section 8.7); compiler/quads.py rewrites it in a fragment shader."""
    return textureLodOffset(sampler, p, _ZERO, 0)


# -- textureProj: nir_lower_tex's projector, 1 / q then a multiply, on every coordinate but the last; an
# offset is not projected
@register_jitable
def _project2(s, t, q):
    inverse = _ONE / q
    return vec2(s * inverse, t * inverse)


@register_jitable
def _project3(s, t, r, q):
    inverse = _ONE / q
    return vec3(s * inverse, t * inverse, r * inverse)


def _last(p):
    """A vec3's z, a vec4's w."""
    return p.z if isinstance(p, vec3) else p.w


@overload(_last)
def _last_overload(p):
    return (lambda p: p.z) if p.n == 3 else (lambda p: p.w)


def _projected_image(sampler, p):
    return _project2(p.x, p.y, _last(p))


def _projected_volume(sampler, p):
    return _project3(p.x, p.y, p.z, p.w)


projected = _by_target("projected", "textureProj's coordinates: p divided by its last component (a vec3's or a "
                       "vec4's; a 3D or shadow lookup's first three of a vec4).",
                       {"2D": _projected_image, "2D integer": _projected_image, "3D": _projected_volume,
                        "shadow": _projected_volume})


def textureProj(sampler, p):
    """texture() at p divided by its last component; in a vertex shader, level of detail 0."""
    return texture(sampler, projected(sampler, p))


def textureProjOffset(sampler, p, offset):
    """textureOffset() at p divided by its last component."""
    return textureOffset(sampler, projected(sampler, p), offset)


def textureProjLod(sampler, p, lod):
    """textureLod() at p divided by its last component."""
    return textureLod(sampler, projected(sampler, p), lod)


def textureProjLodOffset(sampler, p, lod, offset):
    """textureLodOffset() at p divided by its last component."""
    return textureLodOffset(sampler, projected(sampler, p), lod, offset)


# -- lookups whose level of detail comes from derivatives: a fragment shader's quads, textureGrad
@register_jitable
def _same(rho2):
    return rho2, rho2, rho2, rho2


def _image_rho2(sampler, p0, p1, p2, p3):
    return _same(lod.quad_rho2(sampler.ints, p0.x, p0.y, p1.x, p1.y, p2.x, p2.y))


def _volume_rho2(sampler, p0, p1, p2, p3):
    return _same(lod.volume_quad_rho2(sampler.ints, (p0.x, p0.y, p0.z), (p1.x, p1.y, p1.z), (p2.x, p2.y, p2.z)))


def _cube_rho2(sampler, p0, p1, p2, p3):
    """Per pixel, from the direction's derivatives in its quad row and column (lp_build_ddx/ddy: lane 1 - lane
    0 on the lower row, 3 - 2 on the upper; lane 2 - 0 in the left column, 3 - 1 in the right); with no mip
    filter but different min and mag filters, lane 0's for the quad."""
    ints = sampler.ints
    if not cube_map.needs_derivatives(ints, False):
        return _ZERO, _ZERO, _ZERO, _ZERO
    # (ds, dt, dr) along x in the lower and upper rows, along y in the left and right columns
    dx01, dx23 = (p1.x - p0.x, p1.y - p0.y, p1.z - p0.z), (p3.x - p2.x, p3.y - p2.y, p3.z - p2.z)
    dy02, dy13 = (p2.x - p0.x, p2.y - p0.y, p2.z - p0.z), (p3.x - p1.x, p3.y - p1.y, p3.z - p1.z)
    rho0 = cube_map.rho2(ints, p0.x, p0.y, p0.z, dx01, dy02)
    if ints[ts.MIP_FILTER] == ts.MIP_NONE:
        return _same(rho0)
    return (rho0, cube_map.rho2(ints, p1.x, p1.y, p1.z, dx01, dy13), cube_map.rho2(ints, p2.x, p2.y, p2.z, dx23, dy02),
            cube_map.rho2(ints, p3.x, p3.y, p3.z, dx23, dy13))


quad_rho2 = _by_target("quad_rho2", "The squared scale factors of a texture() in a fragment shader, one per lane "
                       "of its quad from the quad's coordinates (compiler/quads.py calls it; sampling.lod). 2D, "
                       "arrays and 3D: one for the quad, from lanes 0, 1 and 2.",
                       {"2D": _image_rho2, "2D integer": _image_rho2, "array": _image_rho2, "shadow": _image_rho2,
                        "3D": _volume_rho2, "cube": _cube_rho2})


def _image_quad(sampler, p, rho2, offset):
    return _rgba(sampler, image_implicit(sampler, _image_where(sampler, p, offset), rho2))


def _integer_quad(sampler, p, rho2, offset):
    return _integer(sampler, p, offset)


def _array_quad(sampler, p, rho2, offset):
    return _rgba(sampler, image_implicit(sampler, _array_where(sampler, p, offset), rho2))


def _volume_quad(sampler, p, rho2, offset):
    return _rgba(sampler, volume_implicit(sampler, _volume_where(sampler, p, offset), rho2))


def _cube_quad(sampler, p, rho2, offset):
    """A lod per pixel with a mip filter (lp_bld_sample_soa.c:3524-3540), else per quad."""
    where = _on_face(sampler.ints, p, False)
    if sampler.ints[ts.MIP_FILTER] != ts.MIP_NONE:
        return _rgba(sampler, cube_gradient(sampler, where, rho2))
    return _rgba(sampler, cube_implicit(sampler, where, rho2))


def _shadow_quad(sampler, p, rho2, offset):
    return shadow_implicit(sampler, _shadow_where(sampler, p, offset), rho2)[0]


quad_texture = _by_target("quad_texture", "texture() or textureOffset() in a fragment shader, in one lane of its "
                          "quad, with the lane's rho2 from quad_rho2 (sampling.filtering's lookup_implicit).",
                          {"2D": _image_quad, "2D integer": _integer_quad, "array": _array_quad,
                           "3D": _volume_quad, "cube": _cube_quad, "shadow": _shadow_quad})


def _image_biased(sampler, p, rho2, bias, offset):
    return _rgba(sampler, image_biased(sampler, _image_where(sampler, p, offset), rho2, bias))


def _integer_biased(sampler, p, rho2, bias, offset):
    return _integer(sampler, p, offset)


def _array_biased(sampler, p, rho2, bias, offset):
    return _rgba(sampler, image_biased(sampler, _array_where(sampler, p, offset), rho2, bias))


def _volume_biased(sampler, p, rho2, bias, offset):
    return _rgba(sampler, volume_biased(sampler, _volume_where(sampler, p, offset), rho2, bias))


def _cube_biased(sampler, p, rho2, bias, offset):
    return _rgba(sampler, cube_biased(sampler, _on_face(sampler.ints, p, False), rho2, bias))


def _shadow_biased(sampler, p, rho2, bias, offset):
    return shadow_biased(sampler, _shadow_where(sampler, p, offset), rho2, bias)[0]


quad_texture_biased = _by_target("quad_texture_biased", "texture(s, p, bias) in a fragment shader (and "
                                 "textureOffset's): its lane's rho2, then a level of detail per pixel "
                                 "(sampling.filtering's lookup_biased).",
                                 {"2D": _image_biased, "2D integer": _integer_biased, "array": _array_biased,
                                  "3D": _volume_biased, "cube": _cube_biased, "shadow": _shadow_biased})


def _image_grad(sampler, p, dPdx, dPdy, offset):
    rho2 = lod.gradient_rho2(sampler.ints, dPdx.x, dPdx.y, dPdy.x, dPdy.y)
    return _rgba(sampler, image_gradient(sampler, _image_where(sampler, p, offset), rho2))


def _integer_grad(sampler, p, dPdx, dPdy, offset):
    return _integer(sampler, p, offset)


def _array_grad(sampler, p, dPdx, dPdy, offset):
    rho2 = lod.gradient_rho2(sampler.ints, dPdx.x, dPdx.y, dPdy.x, dPdy.y)
    return _rgba(sampler, image_gradient(sampler, _array_where(sampler, p, offset), rho2))


def _volume_grad(sampler, p, dPdx, dPdy, offset):
    rho2 = lod.volume_gradient_rho2(sampler.ints, (dPdx.x, dPdx.y, dPdx.z), (dPdy.x, dPdy.y, dPdy.z))
    return _rgba(sampler, volume_gradient(sampler, _volume_where(sampler, p, offset), rho2))


def _cube_grad(sampler, p, dPdx, dPdy, offset):
    rho2 = cube_map.rho2(sampler.ints, p.x, p.y, p.z, (dPdx.x, dPdx.y, dPdx.z), (dPdy.x, dPdy.y, dPdy.z))
    return _rgba(sampler, cube_gradient(sampler, _on_face(sampler.ints, p, False), rho2))


def _shadow_grad(sampler, p, dPdx, dPdy, offset):
    rho2 = lod.gradient_rho2(sampler.ints, dPdx.x, dPdx.y, dPdy.x, dPdy.y)
    return shadow_gradient(sampler, _shadow_where(sampler, p, offset), rho2)[0]


textureGradOffset = _by_target("textureGradOffset", "The texture filtered at p with the level of detail of the "
                               "derivatives dPdx and dPdy (per pixel), and a texel offset.",
                               {"2D": _image_grad, "2D integer": _integer_grad, "array": _array_grad,
                                "3D": _volume_grad, "cube": _cube_grad, "shadow": _shadow_grad})


def textureGrad(sampler, p, dPdx, dPdy):
    """The texture filtered at p with the level of detail of the derivatives dPdx and dPdy (per pixel)."""
    return textureGradOffset(sampler, p, dPdx, dPdy, 0)


def textureProjGrad(sampler, p, dPdx, dPdy):
    """textureGrad() at p divided by its last component (the derivatives as given)."""
    return textureGrad(sampler, projected(sampler, p), dPdx, dPdy)


def textureProjGradOffset(sampler, p, dPdx, dPdy, offset):
    """textureGradOffset() at p divided by its last component."""
    return textureGradOffset(sampler, projected(sampler, p), dPdx, dPdy, offset)


def _register(*functions):
    for function in functions:
        register_jitable(function)


# the implementations, for Numba's calls of them; the public functions composed of others, for the shaders'
_register(_size2, _size3, _fetch2, _fetch_layer, _fetch3, _image_lod, _integer_lod, _array_lod, _volume_lod,
          _cube_lod, _shadow_lod, _projected_image, _projected_volume, _image_rho2, _volume_rho2, _cube_rho2,
          _image_quad, _integer_quad, _array_quad, _volume_quad, _cube_quad, _shadow_quad, _image_biased,
          _integer_biased, _array_biased, _volume_biased, _cube_biased, _shadow_biased, _image_grad, _integer_grad,
          _array_grad, _volume_grad, _cube_grad, _shadow_grad,
          texelFetch, textureLod, textureOffset, texture, textureProj, textureProjOffset, textureProjLod,
          textureProjLodOffset, textureGrad, textureProjGrad, textureProjGradOffset)
