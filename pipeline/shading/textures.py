"""The texture lookup functions (GLSL 3.30 section 8.7) on two-dimensional samplers: textureSize, texelFetch,
texture and textureLod. texture() in a vertex shader has level of detail 0; in a fragment shader, which then
runs over 2x2 quads (compiler/quads.py), quad_rho2 and quad_texture compute it from the quad. A sampler's value is the TextureView of the texture on its unit (pipeline.sampling);
the arithmetic is pipeline.sampling's, llvmpipe's. Each function is plain Python that Numba compiles unchanged;
only the last step, making the gvec4 of the sampler's type (vec4, ivec4 or uvec4) with the texture's swizzle,
has one implementation per texel type."""
import numpy as np
from numba.core import types
from numba.extending import overload, register_jitable

from ..sampling import float_path
from ..sampling import texture_state as ts
from ..sampling import lod
from ..sampling.filtering import integer_lookup, lookup, lookup_biased, lookup_gradient, lookup_implicit
from ..sampling.texel_fetch import level_size, texel_index
from .componentwise import _dual
from .types import _ONE, ivec2, ivec4, uvec4, vec2, vec3, vec4



def decode(view, value):
    """A stored value as a shader reads it: a float texture's decoded (float_path.decode), an integer one's as
    it is."""
    return float_path.decode(view.ints, value) if view.texels.dtype == np.float32 else value


@overload(decode)
def _decode_overload(view, value):
    if view[0].dtype == types.float32:
        return lambda view, value: float_path.decode(view.ints, value)
    return lambda view, value: value


def channels(view, s, t, lod):
    """The four channels of a lookup with an explicit level of detail, before the swizzle."""
    if view.texels.dtype == np.float32:
        return lookup(view, s, t, lod, True)
    return integer_lookup(view, s, t)


@overload(channels)
def _channels_overload(view, s, t, lod):
    if view[0].dtype == types.float32:
        return lambda view, s, t, lod: lookup(view, s, t, lod, True)
    return lambda view, s, t, lod: integer_lookup(view, s, t)


def implicit_channels(view, s, t, rho2):
    """channels() of a lookup whose level of detail comes from its quad (texture() in a fragment shader)."""
    if view.texels.dtype == np.float32:
        return lookup_implicit(view, s, t, rho2)
    return integer_lookup(view, s, t)


@overload(implicit_channels)
def _implicit_channels_overload(view, s, t, rho2):
    if view[0].dtype == types.float32:
        return lambda view, s, t, rho2: lookup_implicit(view, s, t, rho2)
    return lambda view, s, t, rho2: integer_lookup(view, s, t)


def biased_channels(view, s, t, rho2, bias):
    if view.texels.dtype == np.float32:
        return lookup_biased(view, s, t, rho2, bias)
    return integer_lookup(view, s, t)


@overload(biased_channels)
def _biased_channels_overload(view, s, t, rho2, bias):
    if view[0].dtype == types.float32:
        return lambda view, s, t, rho2, bias: lookup_biased(view, s, t, rho2, bias)
    return lambda view, s, t, rho2, bias: integer_lookup(view, s, t)


def gradient_channels(view, s, t, dsdx, dtdx, dsdy, dtdy):
    if view.texels.dtype == np.float32:
        return lookup_gradient(view, s, t, dsdx, dtdx, dsdy, dtdy)
    return integer_lookup(view, s, t)


@overload(gradient_channels)
def _gradient_channels_overload(view, s, t, dsdx, dtdx, dsdy, dtdy):
    if view[0].dtype == types.float32:
        return lambda view, s, t, dsdx, dtdx, dsdy, dtdy: lookup_gradient(view, s, t, dsdx, dtdx, dsdy, dtdy)
    return lambda view, s, t, dsdx, dtdx, dsdy, dtdy: integer_lookup(view, s, t)


def gvec4(view, r, g, b, a, inside=True):
    """The lookup's result as the sampler's type gives it (vec4, ivec4 or uvec4), its channels chosen by the
    texture's swizzle (which gives a missing alpha 1); zero channels where not `inside` the texture."""
    make = {np.float32: vec4, np.int32: ivec4, np.uint32: uvec4}[view.texels.dtype.type]
    return _gvec4(make, 0, 1)(view, r, g, b, a, inside)


def _gvec4(make, zero, one):
    def choose(ints, k, channels):
        source = ints[ts.SWIZZLE_R + k]
        return channels[source] if source < 4 else zero if source == ts.ZERO else one

    def implementation(view, r, g, b, a, inside=True):
        ints = view.ints
        channels = (r, g, b, a) if inside else (zero, zero, zero, zero)
        return make(choose(ints, 0, channels), choose(ints, 1, channels), choose(ints, 2, channels),
                    choose(ints, 3, channels))
    choose = register_jitable(choose)
    return implementation


@overload(gvec4)
def _gvec4_overload(view, r, g, b, a, inside=True):
    make, zero, one = {types.float32: (vec4, np.float32(0.0), np.float32(1.0)),
                       types.int32: (ivec4, np.int64(0), np.int64(1)),
                       types.uint32: (uvec4, np.int64(0), np.int64(1))}[view[0].dtype]
    return _gvec4(make, zero, one)


def textureSize(sampler, lod):
    """The size of level lod (from the base level) of the sampler's texture."""
    width, height = level_size(sampler.ints, lod)
    return ivec2(width, height)


def texelFetch(sampler, p, lod):
    """Texel p of level lod, unfiltered; zeros outside the level (llvmpipe's bounds check)."""
    index = texel_index(sampler.ints, p.x, p.y, lod)
    at = max(index, 0)
    texels = sampler.texels
    return gvec4(sampler, decode(sampler, texels[at]), decode(sampler, texels[at + 1]),
                 decode(sampler, texels[at + 2]), decode(sampler, texels[at + 3]), index >= 0)


def texture(sampler, p):
    """The texture filtered at p. In a vertex shader the level of detail is 0 (GLSL 3.30 section 8.7)."""
    r, g, b, a = channels(sampler, p.x, p.y, np.float32(0.0))
    return gvec4(sampler, r, g, b, a)


def quad_rho2(sampler, p0, p1, p2):
    """The squared scale factor of a texture() in a fragment shader, from its quad's lanes 0, 1 and 2
    (compiler/quads.py calls it; sampling.lod)."""
    return lod.quad_rho2(sampler.ints, p0.x, p0.y, p1.x, p1.y, p2.x, p2.y)


def quad_texture(sampler, p, rho2):
    """texture() in a fragment shader, in one lane of its quad, whose rho2 quad_rho2 gave: an implicit level
    of detail, per quad (sampling.filtering.lookup_implicit)."""
    r, g, b, a = implicit_channels(sampler, p.x, p.y, rho2)
    return gvec4(sampler, r, g, b, a)


def quad_texture_biased(sampler, p, rho2, bias):
    """texture(s, p, bias) in a fragment shader: its quad's rho2, then a level of detail per pixel
    (sampling.filtering.lookup_biased)."""
    r, g, b, a = biased_channels(sampler, p.x, p.y, rho2, bias)
    return gvec4(sampler, r, g, b, a)


@register_jitable
def _project(s, t, q):
    inverse = _ONE / q
    return vec2(s * inverse, t * inverse)


def projected(p):
    """textureProj's coordinates: p.xy times 1 / q, q the last component of a vec3 or vec4 (nir_lower_tex's
    projector, a reciprocal then a multiply)."""
    return _project(p.x, p.y, p.z if isinstance(p, vec3) else p.w)


@overload(projected)
def _projected_overload(p):
    if p.n == 3:
        return lambda p: _project(p.x, p.y, p.z)
    return lambda p: _project(p.x, p.y, p.w)


def textureProj(sampler, p):
    """texture() at p.xy / q, q the last component of p (vec3 or vec4); in a vertex shader, level of detail 0."""
    return texture(sampler, projected(p))


def textureGrad(sampler, p, dPdx, dPdy):
    """The texture filtered at p with the level of detail of the derivatives dPdx and dPdy (per pixel)."""
    r, g, b, a = gradient_channels(sampler, p.x, p.y, dPdx.x, dPdx.y, dPdy.x, dPdy.y)
    return gvec4(sampler, r, g, b, a)


def textureLod(sampler, p, lod):
    """The texture filtered at p with level of detail lod."""
    r, g, b, a = channels(sampler, p.x, p.y, lod)
    return gvec4(sampler, r, g, b, a)


for _function in (textureSize, texelFetch, texture, quad_rho2, quad_texture, quad_texture_biased, textureProj,
                  textureGrad, textureLod):
    _dual(_function)
