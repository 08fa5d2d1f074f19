"""The dialect's built-in functions, declared once: each one's GLSL 3.30 signatures (section 8) and its
spelling in GLSL. The type checker (typecheck.py) types calls from these declarations, the translator
(glsl_writer.py) spells them, and the README's dialect table lists them.

A signature is a tuple of parameter patterns and a result pattern:
  "T"  genType: float, vec2, vec3 or vec4, the same type wherever T appears in one call
  "I"  genIType: int, ivec2, ivec3 or ivec4        "U"  genUType: uint, uvec2, uvec3 or uvec4
  "f"  float      "i"  int      "u"  uint      "b"  bool (a result)      "v3"  vec3
  "M"  mat2, mat3 or mat4, the same type wherever M appears in one call
  "V"  vec2, vec3 or vec4, the same wherever V appears ("outer": the square matrix of V's size)
  "IV", "UV"  an ivec or a uvec of 2 to 4 components, the same wherever it appears
  "B"  bvec2, bvec3 or bvec4, the same wherever B appears
  "S2"  gsampler2D: sampler2D, isampler2D or usampler2D; "SM" gsampler2DMS: sampler2DMS, isampler2DMS or
        usampler2DMS; "SC" samplerCube, "SA" sampler2DArray, "S3" sampler3D, "SS" sampler2DShadow; "v2", "v4",
        "iv2", "iv3" those vectors
A result may also be "BV" (the bvec of the call's vector size), "IT", "UT", "TI", "TU" (int, uint and float
types of the size of T, I or U: floatBitsToInt(vec3) is an ivec3) and "G4" (what the sampler S2 or SM gives: gvec4). An int or uint argument (scalar or vector)
where a float type is expected is converted (GLSL 3.30 sections 4.1.10 and 6.1), when no signature takes it
as it is; an int literal where a uint is expected is a uint (GLSL writes 7u).
"""
from dataclasses import dataclass

from .. import glsl
from ..shading.types import SAMPLERS, component_type, vector_size, vector_type

FLOAT_TYPES = ("float", "vec2", "vec3", "vec4")
MATRIX_TYPES = ("mat2", "mat3", "mat4")


@dataclass(frozen=True)
class Builtin:
    name: str                       # the Python name, in pipeline.glsl
    signatures: tuple               # ((parameter patterns...), result pattern), tried in order
    glsl_name: str = ""             # its GLSL spelling, when it differs

    @property
    def spelling(self):
        return self.glsl_name or self.name

    def result(self, arguments, literals=()):
        """(result type, {index: type} of the arguments converted), or None if no signature fits. `literals`:
        the indices of the arguments that are non-negative int literals (they may stand for a uint)."""
        for allow_conversion in (False, True):
            for parameters, result in self.signatures:
                if len(parameters) == len(arguments):
                    bound = _bind(parameters, arguments, literals, allow_conversion)
                    if bound is not None:
                        generic, converted = bound
                        return generic.get(result, _FIXED.get(result)), converted
        return None

    def describe_signatures(self):
        return " or ".join(f"{self.spelling}({', '.join(_spelled(p) for p in parameters)})"
                           for parameters, _ in self.signatures)


_ONE_SAMPLER = {"SC": "samplerCube", "SA": "sampler2DArray", "S3": "sampler3D", "SS": "sampler2DShadow"}
_FIXED = {"f": "float", "i": "int", "u": "uint", "b": "bool", "v2": "vec2", "v3": "vec3", "v4": "vec4", "iv2": "ivec2",
          "iv3": "ivec3"}
_GENERIC = {"T": FLOAT_TYPES, "I": ("int", "ivec2", "ivec3", "ivec4"), "U": ("uint", "uvec2", "uvec3", "uvec4"),
            "M": MATRIX_TYPES, "V": ("vec2", "vec3", "vec4"), "IV": ("ivec2", "ivec3", "ivec4"),
            "UV": ("uvec2", "uvec3", "uvec4"), "B": ("bvec2", "bvec3", "bvec4"),
            "S2": tuple(name for name, sampler in SAMPLERS.items() if sampler.target == "2D"),
            "SM": tuple(name for name, sampler in SAMPLERS.items() if sampler.target == "ms"),
            **{pattern: (name,) for pattern, name in _ONE_SAMPLER.items()}}
VECTOR_TYPES = _GENERIC["V"]
BOOL_VECTOR_TYPES = _GENERIC["B"]


def _spelled(pattern):
    return _FIXED.get(pattern) or _ONE_SAMPLER.get(pattern) or {"S2": "gsampler2D", "SM": "gsampler2DMS"}.get(pattern,
                                                                                                          pattern)


def _accepts(pattern, argument):
    return argument == _FIXED[pattern] if pattern in _FIXED else argument in _GENERIC[pattern]


def _bind(parameters, arguments, literals, allow_conversion):
    generic, converted = {}, {}
    for index, (pattern, argument) in enumerate(zip(parameters, arguments)):
        if index in literals and argument == "int" and pattern in ("u", "U") and not _accepts(pattern, argument):
            argument = "uint"
            converted[index] = "uint"                 # a literal 7 where a uint goes: 7u
        if allow_conversion and not _accepts(pattern, argument) and component_type(argument) in ("int", "uint") \
                and argument not in MATRIX_TYPES:
            as_float = vector_type("float", vector_size(argument))
            if _accepts(pattern, as_float):
                argument = converted[index] = as_float
        if not _accepts(pattern, argument):
            return None
        if pattern not in _FIXED and generic.setdefault(pattern, argument) != argument:
            return None
    for sampler in ("S2", "SM"):
        if sampler in generic:
            generic["G4"] = SAMPLERS[generic[sampler]].result
    sizes = {vector_size(t) for p, t in generic.items() if p in ("V", "IV", "UV", "B")}
    if len(sizes) > 1:
        return None                                   # mix(vec3, vec3, bvec2)
    for pattern in ("T", "I", "U", "V", "IV", "UV", "B"):
        if pattern in generic:
            n = vector_size(generic[pattern])
            generic.update({"outer": f"mat{n}", "BV": vector_type("bool", n), "IT": vector_type("int", n),
                            "UT": vector_type("uint", n), "TI": vector_type("float", n),
                            "TU": vector_type("float", n)})
    return generic, converted


# the lookups' (sampler, coordinate) -> result, by sampler: those with offsets, the cube's (none), projected ones
_LOOKUPS = ((("S2", "v2"), "G4"), (("SA", "v3"), "v4"), (("S3", "v3"), "v4"), (("SS", "v3"), "f"))
_CUBE = (("SC", "v3"), "v4")
_PROJECTED = ((("S2", "v3"), "G4"), (("S2", "v4"), "G4"), (("S3", "v4"), "v4"), (("SS", "v4"), "f"))
# per sampler: the offset's type, and the gradients' (textureGrad's dPdx and dPdy)
_OFFSET = {"S2": "iv2", "SA": "iv2", "S3": "iv3", "SS": "iv2"}
_GRADIENT = {"S2": "v2", "SA": "v2", "S3": "v3", "SS": "v2", "SC": "v3"}


def _offset(signatures):
    """Each signature with the sampler's texel offset last (GLSL 3.30 section 8.7's *Offset functions)."""
    return tuple((parameters + (_OFFSET[parameters[0]],), result) for parameters, result in signatures)


def _lod(signatures):
    return tuple((parameters + ("f",), result) for parameters, result in signatures)


def _gradients(signatures):
    return tuple((parameters + (_GRADIENT[parameters[0]],) * 2, result) for parameters, result in signatures)


def _with_bias(*signatures):
    """Each lookup signature, then each with a float bias last (GLSL 3.30 section 8.7's [, float bias])."""
    return signatures + tuple((parameters + ("f",), result) for parameters, result in signatures)


def _declare(signatures, *names, **options):
    return {name: Builtin(name, signatures, **options) for name in names}


_T1 = ((("T",), "T"),)
_T2 = ((("T", "T"), "T"),)

BUILTINS = {
    # angle and trigonometry (8.1), exponential (8.2): componentwise
    **_declare(_T1, "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "sinh", "cosh", "tanh", "asinh",
               "acosh", "atanh",
               "exp", "log", "exp2", "log2", "sqrt", "inversesqrt"),
    **_declare(_T1 + _T2, "atan"),
    **_declare(_T2, "pow"),
    # common (8.3)
    **_declare(_T1, "floor", "ceil", "trunc", "round", "roundEven", "fract"),
    **_declare(((("I",), "I"),) + _T1, "abs", "sign"),
    **_declare(_T2 + ((("T", "f"), "T"),), "mod"),
    **_declare(((("I", "I"), "I"), (("I", "i"), "I"), (("U", "U"), "U"), (("U", "u"), "U")) + _T2
               + ((("T", "f"), "T"),), "min", "max"),
    **_declare(((("I", "I", "I"), "I"), (("I", "i", "i"), "I"), (("U", "U", "U"), "U"), (("U", "u", "u"), "U"),
                (("T", "T", "T"), "T"), (("T", "f", "f"), "T")), "clamp"),
    **_declare(((("T", "T", "T"), "T"), (("T", "T", "f"), "T"), (("V", "V", "B"), "V")), "mix"),
    **_declare(_T2 + ((("f", "T"), "T"),), "step"),
    **_declare(((("T", "T", "T"), "T"), (("f", "f", "T"), "T")), "smoothstep"),
    **_declare(((("T", "T", "T"), "T"),), "fma"),
    **_declare(((("f",), "b"), (("V",), "BV")), "isnan", "isinf"),
    **_declare(((("T",), "IT"),), "floatBitsToInt"),
    **_declare(((("T",), "UT"),), "floatBitsToUint"),
    **_declare(((("I",), "TI"),), "intBitsToFloat"),
    **_declare(((("U",), "TU"),), "uintBitsToFloat"),
    **_declare(((("T",), "T"),), "modf"),                   # fraction, whole = modf(x): two results
    # geometric (8.4)
    **_declare(((("T",), "f"),), "length"),
    **_declare(((("T", "T"), "f"),), "distance", "dot"),
    **_declare(((("v3", "v3"), "v3"),), "cross"),
    **_declare(_T1, "normalize"),
    **_declare(((("T", "T", "T"), "T"),), "faceforward"),
    **_declare(_T2, "reflect"),
    **_declare(((("T", "T", "f"), "T"),), "refract"),
    # vector relational (8.6)
    **_declare(((("V", "V"), "BV"), (("IV", "IV"), "BV"), (("UV", "UV"), "BV")), "lessThan", "lessThanEqual",
               "greaterThan", "greaterThanEqual"),
    **_declare(((("V", "V"), "BV"), (("IV", "IV"), "BV"), (("UV", "UV"), "BV"), (("B", "B"), "BV")), "equal",
               "notEqual"),
    **_declare(((("B",), "b"),), "any", "all"),
    "not_": Builtin("not_", ((("B",), "BV"),), glsl_name="not"),
    # matrix (8.5)
    **_declare(((("M",), "M"),), "transpose", "inverse"),
    **_declare(((("M",), "f"),), "determinant"),
    **_declare(((("M", "M"), "M"),), "matrixCompMult"),
    **_declare(((("V", "V"), "outer"),), "outerProduct"),     # square only: the dialect has no mat2x3
    # derivatives (8.8): fragment shaders only (compiler/quads.py computes them)
    **_declare(_T1, "dFdx", "dFdy", "fwidth"),
    # texture lookup (8.7)
    **_declare(((("S2", "i"), "iv2"), (("SC", "i"), "iv2"), (("SS", "i"), "iv2"), (("SA", "i"), "iv3"),
                (("S3", "i"), "iv3"), (("SM",), "iv2")), "textureSize"),
    **_declare(((("S2", "iv2", "i"), "G4"), (("SA", "iv3", "i"), "v4"), (("S3", "iv3", "i"), "v4"),
                (("SM", "iv2", "i"), "G4")), "texelFetch"),       # a multisampled texture's: pixel, sample
    **_declare(((("S2", "iv2", "i", "iv2"), "G4"), (("SA", "iv3", "i", "iv2"), "v4"), (("S3", "iv3", "i", "iv3"), "v4")),
               "texelFetchOffset"),
    **_declare(_with_bias(*_LOOKUPS, _CUBE), "texture"),
    **_declare(_with_bias(*_offset(_LOOKUPS)), "textureOffset"),
    **_declare(_with_bias(*_PROJECTED), "textureProj"),
    **_declare(_with_bias(*_offset(_PROJECTED)), "textureProjOffset"),
    **_declare(_lod(_LOOKUPS + (_CUBE,)), "textureLod"),
    **_declare(_offset(_lod(_LOOKUPS)), "textureLodOffset"),
    **_declare(_lod(_PROJECTED), "textureProjLod"),
    **_declare(_offset(_lod(_PROJECTED)), "textureProjLodOffset"),
    **_declare(_gradients(_LOOKUPS + (_CUBE,)), "textureGrad"),
    **_declare(_offset(_gradients(_LOOKUPS)), "textureGradOffset"),
    **_declare(_gradients(_PROJECTED), "textureProjGrad"),
    **_declare(_offset(_gradients(_PROJECTED)), "textureProjGradOffset"),
}

FRAGMENT_ONLY = ("dFdx", "dFdy", "fwidth")
# the lookups whose texel offset must be a constant expression (GLSL 3.30 section 8.7), by its argument's index;
# and those that may end with a bias, by their arguments with one (a fragment shader's only)
OFFSET_ARGUMENT = {"textureOffset": 2, "textureProjOffset": 2, "texelFetchOffset": 3, "textureLodOffset": 3,
                   "textureProjLodOffset": 3, "textureGradOffset": 4, "textureProjGradOffset": 4}
BIASED_ARGUMENTS = {"texture": 3, "textureProj": 3, "textureOffset": 4, "textureProjOffset": 4}

# The dialect object each declaration describes (a shader may import a built-in under another name).
BY_OBJECT = {id(getattr(glsl, name)): builtin for name, builtin in BUILTINS.items()}

# Words a GLSL 3.30 shader cannot use as a name (section 3.6: keywords and reserved words), and the names of
# its built-in functions and types, which a user's function or global cannot take either.
RESERVED_WORDS = frozenset("""
attribute const uniform varying layout centroid flat smooth noperspective break continue do for while switch
case default if else in out inout float int void bool true false invariant discard return mat2 mat3 mat4
mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3
bvec4 uint uvec2 uvec3 uvec4 lowp mediump highp precision sampler1D sampler2D sampler3D samplerCube
sampler1DShadow sampler2DShadow samplerCubeShadow sampler1DArray sampler2DArray sampler1DArrayShadow
sampler2DArrayShadow isampler1D isampler2D isampler3D isamplerCube isampler1DArray isampler2DArray usampler1D
usampler2D usampler3D usamplerCube usampler1DArray usampler2DArray sampler2DRect sampler2DRectShadow
isampler2DRect usampler2DRect samplerBuffer isamplerBuffer usamplerBuffer sampler2DMS isampler2DMS
usampler2DMS sampler2DMSArray isampler2DMSArray usampler2DMSArray struct
common partition active asm class union enum typedef template this packed goto inline noinline volatile
public static extern external interface long short double half fixed unsigned superp input output hvec2
hvec3 hvec4 dvec2 dvec3 dvec4 fvec2 fvec3 fvec4 sampler3DRect filter image1D image2D image3D imageCube
iimage1D iimage2D iimage3D iimageCube uimage1D uimage2D uimage3D uimageCube image1DArray image2DArray
iimage1DArray iimage2DArray uimage1DArray uimage2DArray image1DShadow image2DShadow image1DArrayShadow
image2DArrayShadow imageBuffer iimageBuffer uimageBuffer sizeof cast namespace using row_major patch sample
subroutine resource main
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2 sqrt
inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep isnan
isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat length distance dot cross normalize
faceforward reflect refract matrixCompMult outerProduct transpose determinant inverse lessThan lessThanEqual
greaterThan greaterThanEqual equal notEqual any all not texture textureSize textureProj textureLod
textureOffset texelFetch texelFetchOffset textureProjOffset textureLodOffset textureProjLod
textureProjLodOffset textureGrad textureGradOffset textureProjGrad textureProjGradOffset dFdx dFdy fwidth
noise1 noise2 noise3 noise4 EmitVertex EndPrimitive fma
""".split())


def is_reserved(name):
    """Whether GLSL refuses `name` for a variable or function of the user's (also gl_ names and any with __)."""
    return name in RESERVED_WORDS or name.startswith("gl_") or "__" in name
