"""The dialect's built-in functions, declared once: each one's GLSL 3.30 signatures (section 8) and its
spelling in GLSL. The type checker (typecheck.py) types calls from these declarations, the translator
(glsl_writer.py) spells them, and the README's dialect table lists them.

A signature is a tuple of parameter patterns and a result pattern:
  "T"  genType: float, vec2, vec3 or vec4, the same type wherever T appears in one call
  "f"  float      "i"  int      "b"  bool (a result)      "v3"  vec3
  "M"  mat2, mat3 or mat4, the same type wherever M appears in one call
  "V"  vec2, vec3 or vec4, the same wherever V appears ("outer": the square matrix of V's size)
  "B"  bvec2, bvec3 or bvec4, the same wherever B appears ("BV": the bvec of V's or B's size)
An int argument where a float is expected is converted (GLSL 3.30 section 4.1.10, implicit conversions).
"""
from dataclasses import dataclass

from .. import glsl

FLOAT_TYPES = ("float", "vec2", "vec3", "vec4")
MATRIX_TYPES = ("mat2", "mat3", "mat4")


@dataclass(frozen=True)
class Builtin:
    name: str                       # the Python name, in pipeline.glsl
    signatures: tuple               # ((parameter patterns...), result pattern), tried in order
    glsl_name: str = ""             # its GLSL spelling, when it differs
    integer_overload: bool = False  # GLSL also has an int version (abs, sign, min, max, clamp)

    @property
    def spelling(self):
        return self.glsl_name or self.name

    def result(self, arguments):
        """(result type, indices of the int arguments converted to float), or None if no signature fits."""
        if self.integer_overload and arguments and all(a == "int" for a in arguments):
            return ("int", []) if len(arguments) == len(self.signatures[0][0]) else None
        for parameters, result in self.signatures:
            if len(parameters) == len(arguments):
                bound = _bind(parameters, arguments)
                if bound is not None:
                    generic, converted = bound
                    return generic.get(result, _FIXED.get(result)), converted
        return None

    def describe_signatures(self):
        return " or ".join(f"{self.spelling}({', '.join(p)})" for p, _ in self.signatures)


_FIXED = {"f": "float", "i": "int", "b": "bool", "v3": "vec3"}
VECTOR_TYPES = ("vec2", "vec3", "vec4")
BOOL_VECTOR_TYPES = ("bvec2", "bvec3", "bvec4")


def _bind(parameters, arguments):
    generic, converted = {}, []
    for index, (pattern, argument) in enumerate(zip(parameters, arguments)):
        if argument == "int" and pattern in ("f", "T"):
            argument = "float"
            converted.append(index)
        if pattern in _FIXED:
            if argument != _FIXED[pattern]:
                return None
        else:
            allowed = {"T": FLOAT_TYPES, "M": MATRIX_TYPES, "V": VECTOR_TYPES, "B": BOOL_VECTOR_TYPES}[pattern]
            if argument not in allowed or generic.setdefault(pattern, argument) != argument:
                return None
    if "V" in generic and "B" in generic and generic["V"][-1] != generic["B"][-1]:
        return None                                   # mix(vec3, vec3, bvec2)
    if "V" in generic:
        generic["outer"], generic["BV"] = f"mat{generic['V'][-1]}", f"bvec{generic['V'][-1]}"
    if "B" in generic:
        generic["BV"] = generic["B"]
    return generic, converted


def _declare(signatures, *names, **options):
    return {name: Builtin(name, signatures, **options) for name in names}


_T1 = ((("T",), "T"),)
_T2 = ((("T", "T"), "T"),)

BUILTINS = {
    # angle and trigonometry (8.1), exponential (8.2): componentwise
    **_declare(_T1, "radians", "degrees", "sin", "cos", "tan", "asin", "acos",
               "exp", "log", "exp2", "log2", "sqrt", "inversesqrt"),
    **_declare(_T1 + _T2, "atan"),
    **_declare(_T2, "pow"),
    # common (8.3)
    **_declare(_T1, "floor", "ceil", "trunc", "round", "roundEven", "fract"),
    **_declare(_T1, "abs", "sign", integer_overload=True),
    **_declare(_T2 + ((("T", "f"), "T"),), "mod"),
    **_declare(_T2 + ((("T", "f"), "T"),), "min", "max", integer_overload=True),
    **_declare(((("T", "T", "T"), "T"), (("T", "f", "f"), "T")), "clamp", integer_overload=True),
    **_declare(((("T", "T", "T"), "T"), (("T", "T", "f"), "T"), (("V", "V", "B"), "V")), "mix"),
    **_declare(_T2 + ((("f", "T"), "T"),), "step"),
    **_declare(((("T", "T", "T"), "T"), (("f", "f", "T"), "T")), "smoothstep"),
    **_declare(((("T", "T", "T"), "T"),), "fma"),
    **_declare(((("f",), "b"), (("V",), "BV")), "isnan", "isinf"),
    **_declare(((("f",), "i"),), "floatBitsToInt"),           # vector forms: with ivec
    **_declare(((("i",), "f"),), "intBitsToFloat"),
    # geometric (8.4)
    **_declare(((("T",), "f"),), "length"),
    **_declare(((("T", "T"), "f"),), "distance", "dot"),
    **_declare(((("v3", "v3"), "v3"),), "cross"),
    **_declare(_T1, "normalize"),
    **_declare(((("T", "T", "T"), "T"),), "faceforward"),
    **_declare(_T2, "reflect"),
    **_declare(((("T", "T", "f"), "T"),), "refract"),
    # vector relational (8.6)
    **_declare(((("V", "V"), "BV"),), "lessThan", "lessThanEqual", "greaterThan", "greaterThanEqual"),
    **_declare(((("V", "V"), "BV"), (("B", "B"), "BV")), "equal", "notEqual"),
    **_declare(((("B",), "b"),), "any", "all"),
    "not_": Builtin("not_", ((("B",), "BV"),), glsl_name="not"),
    # matrix (8.5)
    **_declare(((("M",), "M"),), "transpose", "inverse"),
    **_declare(((("M",), "f"),), "determinant"),
    **_declare(((("M", "M"), "M"),), "matrixCompMult"),
    **_declare(((("V", "V"), "outer"),), "outerProduct"),     # square only: the dialect has no mat2x3
}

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
