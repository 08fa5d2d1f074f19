"""Mesa's algebraic rewrites, as compiler/algebraic.py mirrors them: each rule's expressions, on scalars and
vectors, give llvmpipe's bits (and debug mode's) on 64 inputs each, negative ones included. Before the rules,
llvmpipe computed pow(x, 2.0) as x * x and the emulator did not (26.7% of values equal), and 13 of the first 21
cases here differed (notes/llvmpipe-corrections.md); the last ones check that a written order NIR keeps is kept. Not yet mirrored, found by the fuzzer: arithmetic
on a cross product such as distance(u, u + cross(u, v)) and cross(v, w) - v.zxy, which still differ on some
inputs."""
import pytest

from pipeline.compiler.algebraic import CALLED, COMPILED_RULES, Algebraic
from pipeline.compiler.interface import source_tree
from pipeline.compiler.link import link
from pipeline.compiler.transform import _builtin_names
from pipeline.compiler.typecheck import check
from pipeline.tools.expression_fuzz import Evaluator, Node, program_source
from pipeline.tools.scene import load_module

PER_PROGRAM = 24     # as the expression fuzzer: llvmpipe draws garbage past some 80 nested ifs
CASES = [
    ("float", "pow(v_b, 2.0)"), ("float", "pow(v_a.x, 2.0)"), ("vec3", "pow(v_a, vec3(2.0))"),
    ("float", "pow(v_b * u_s, 4.0)"), ("vec3", "pow(v_a, vec3(4.0, 4.0, 4.0))"), ("float", "pow(v_a.y, 1.0)"),
    ("float", "exp2(log2(v_b) * 2.0)"), ("float", "exp2(log2(v_b) * v_a.x)"), ("vec3", "exp2(v_a.zxy * log2(v_a))"),
    ("float", "log2(sqrt(v_b))"), ("vec3", "log2(sqrt(v_a))"), ("float", "sqrt(v_a.x) * sqrt(v_a.x)"),
    ("vec3", "v_a * 1.0"), ("float", "v_b * 1"), ("float", "v_b + 0.0"), ("float", "0.0 + v_a.z"),
    ("float", "v_a.x * 0.0"), ("vec3", "v_a * 0.0"), ("float", "v_a.y * -1.0"), ("vec3", "vec3(-1.0) * v_a"),
    ("float", "pow(v_a.x * 1.0, 2.0) + 0.0"),
    ("float", "v_a.x - v_a.x"), ("float", "(v_a.x + v_b) - v_a.x"), ("vec3", "u_v + (v_a - u_v)"),
    ("float", "v_a.x - (v_a.x + v_b)"),  # as written: NIR has no rule for it
    ("float", "exp2(log2(v_b))"), ("vec3", "log2(exp2(v_a))"), ("float", "exp(log(v_b))"), ("float", "log(exp(v_a.y))"),
    ("float", "log2(1.0 / v_b)"), ("float", "log2(inversesqrt(v_b))"), ("float", "log2(pow(v_b, v_a.x))"),
    ("float", "sqrt(exp2(v_a.x))"), ("vec3", "1.0 / exp2(v_a)"), ("float", "inversesqrt(exp2(v_a.z))"),
    ("float", "exp2(v_a.x) * exp2(v_b)"), ("float", "1.0 / (1.0 / v_a.x)"), ("float", "1.0 / inversesqrt(v_b)"),
    ("float", "v_a.x * v_b + v_a.x * v_a.z"), ("vec3", "v_a * u_v + v_a.zxy * v_a"),
    ("float", "(v_a.x + 1.0) - 1.0"), ("float", "(v_a.x + 1.5) - 0.25"), ("float", "0.5 * (v_b * 3.0)"), ("float", "2.0 - (v_a.z + 0.5)"),
    ("vec3", "(v_a - 0.75) + 0.25"), ("float", "(v_a.y - 0.125) - 3.0"), ("float", "0.75 + (v_b + 0.1)"),
    ("vec3", "0.3 * (v_a * u_v)"),
    ("float", "(v_a.x * v_b + v_a.y * u_s) + 0.7"), ("float", "v_a.x * v_b + v_a.y * u_s + v_a.z"),
    ("vec3", "v_a + (u_v * v_b + v_a.zxy * v_a)"), ("float", "v_a.x * v_b - v_a.y * u_s - v_a.z"),
    ("float", "v_a.x * v_b - v_a.y"),
    # dot, length, distance and cross written out, as NIR scalarizes them, then the rules: a common factor
    ("float", "dot(v_a, v_a.zxy)"), ("float", "dot(v_a.zxy, v_a) - v_b"), ("float", "length(vec3(v_b, v_b, v_b))"),
    ("float", "dot(v_a, vec3(0.5))"), ("vec3", "cross(v_a, v_a)"), ("vec3", "mod(v_a, cross(v_a, v_a.zxy))"),
    ("float", "dot(v_a, u_v)"), ("vec3", "cross(vec3(0.0), v_a)"), ("float", "0.0 - v_a.x * v_b"), ("float", "v_b - 0.0"),
    # zeros GLSL IR sees (then 0 - a is -a: -0.0) and zeros only NIR finds (folded: +0.0)
    ("vec3", "cross(cross(u_v, u_v).yzx, v_a)"), ("vec3", "cross((u_v - u_v), v_a)"),
    ("float", "(v_a.x - v_a.x) - (v_b - v_b)"),
    ("float", "length(v_a - u_v) + distance(v_a.xy, u_v.zy)"),
    # reflect, normalize and faceforward through their dot products
    ("float", "length(reflect(v_a.zxy, v_a))"), ("vec3", "reflect(v_a.zxy, v_a)"), ("vec3", "normalize(vec3(v_b, v_b, v_a.x))"),
    ("vec3", "faceforward(v_a, v_a.zxy, v_a)"), ("float", "dot(normalize(v_a), v_a.zxy)"),
    # mix as GLSL IR simplifies it and nir_lower_flrp lowers it: exact x*(1 - t) + y*t for a constant t, for y = 1 or
    # -1, and where two mixes share x and t (or y and t); (1 - t) + y*t for x = 1; else x + t*(y - x)
    ("vec3", "mix(v_a, u_v, 0.3)"), ("float", "mix(v_b, v_a.x, 0.25)"), ("vec3", "mix(v_a, u_v, v_b)"),
    ("float", "mix(1.0, v_b, v_a.x)"), ("float", "mix(-1.0, v_b, v_a.x)"), ("float", "mix(v_a.x, 1.0, v_b)"),
    ("float", "mix(v_a.x, -1.0, v_b)"), ("float", "mix(0.5, 2.0, v_b)"), ("float", "mix(1.0, 5000.0, v_b)"),
    ("float", "mix(v_a.x, v_a.y, v_b) + mix(v_a.x, v_a.z, v_b)"), ("vec3", "mix(v_a, u_v, v_b) + mix(u_v, v_a, v_b)"),
    ("vec3", "mix(v_a, u_v, v_b) + mix(v_a, v_a.zxy, v_b)"), ("float", "mix(v_a.y, 0.0, v_b)"),
    ("float", "mix(0.0, v_a.y, v_b)"), ("float", "mix(v_a.x, v_a.x, v_b)"), ("vec3", "mix(v_a, u_v, vec3(0.7))"),
    ("vec3", "mix(vec3(1.0), v_a, v_b)"), ("float", "float(int(v_a.x * 3.0))"),
    # exp and log written out as glsl_to_nir writes them, then the rules: constants gathered, negation moved out
    ("float", "exp(v_a.x * 3.0)"), ("float", "exp(-(v_b * 0.75))"), ("float", "2.0 * log(v_a.x * 7.0)"),
    ("float", "exp(v_b) * exp(u_s)"), ("vec3", "-v_a * u_v"),
    # the hyperbolic functions as Mesa's GLSL compiler writes them
    ("float", "sinh(v_a.x * 3.0)"), ("float", "cosh(v_b - 0.5)"), ("vec3", "tanh(v_a * 4.0 - 2.0)"),
    ("float", "asinh(v_b * 12.0 - 6.0)"), ("float", "acosh(v_a.y * 5.0 + 1.0)"), ("float", "atanh(v_a.z * 1.9 - 0.95)"),
    # written order kept: no rule moves a constant into a sum or product of two values here
    ("float", "(v_b * v_a.x) * 0.3"), ("float", "(v_a.y + v_b) + 0.25"), ("float", "(v_a.x * v_b + v_a.y) + 0.7"),
]


def test_every_rule_is_used_by_a_case(tmp_path):
    path = tmp_path / "cases.py"
    path.write_text(program_source([Node("leaf", type_, source) for type_, source in CASES]))
    module = load_module(path)
    fragment = link(module.vertex, module.fragment).fragment
    used = set()

    class Recording(Algebraic):
        def build(self, template, bound, where):
            used.add(id(template))
            return super().build(template, bound, where)

    names = {stem: stem for stem in (*CALLED, "vec2", "vec3", "vec4")}
    Recording(check(fragment).expression_types(module.fragment), _builtin_names(module.fragment), names,
              module.fragment.__globals__).visit(source_tree(module.fragment))
    assert [rule.text for rule in COMPILED_RULES if id(rule.replace) not in used] == []


@pytest.mark.gl
def test_rewritten_expressions_agree_with_llvmpipe(tmp_path):
    evaluator, found = Evaluator(tmp_path), []
    for start in range(0, len(CASES), PER_PROGRAM):
        cases = CASES[start:start + PER_PROGRAM]
        found += [(source, what) for (_, source), what in
                  zip(cases, evaluator.differences([Node("leaf", type_, source) for type_, source in cases])) if what]
    assert found == []
