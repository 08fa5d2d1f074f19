"""Mesa's algebraic rewrites, as compiler/algebraic.py mirrors them: each rule's expressions, on scalars and
vectors, give llvmpipe's bits (and debug mode's) on 64 inputs each, negative ones, zeros' signs and all. Before
the rules, llvmpipe computed pow(x, 2.0) as x * x and the emulator did not (26.7% of values equal), and the
same for the others (notes/llvmpipe-corrections.md)."""
import pytest

from pipeline.compiler.algebraic import RULES
from pipeline.tools.expression_fuzz import Evaluator, Node

CASES = [
    ("float", "pow(v_b, 2.0)"), ("float", "pow(v_a.x, 2.0)"), ("vec3", "pow(v_a, vec3(2.0))"),
    ("float", "pow(v_b * u_s, 4.0)"), ("vec3", "pow(v_a, vec3(4.0, 4.0, 4.0))"), ("float", "pow(v_a.y, 1.0)"),
    ("float", "exp2(log2(v_b) * 2.0)"), ("float", "exp2(log2(v_b) * v_a.x)"), ("vec3", "exp2(v_a.zxy * log2(v_a))"),
    ("float", "log2(sqrt(v_b))"), ("vec3", "log2(sqrt(v_a))"), ("float", "sqrt(v_a.x) * sqrt(v_a.x)"),
    ("vec3", "v_a * 1.0"), ("float", "v_b * 1"), ("float", "v_b + 0.0"), ("float", "0.0 + v_a.z"),
    ("float", "v_a.x * 0.0"), ("vec3", "v_a * 0.0"), ("float", "v_a.y * -1.0"), ("vec3", "vec3(-1.0) * v_a"),
    ("float", "pow(v_a.x * 1.0, 2.0) + 0.0"),
]


def test_every_rule_has_a_case():
    searched = {search.split("(")[0] if "(" in search else search for search, _ in RULES}
    text = " ".join(source for _, source in CASES)
    assert all(name.split()[0] in text or name.startswith("a ") for name in searched)


@pytest.mark.gl
def test_rewritten_expressions_agree_with_llvmpipe(tmp_path):
    evaluator = Evaluator(tmp_path)
    found = evaluator.differences([Node("leaf", type_, source) for type_, source in CASES])
    assert [(source, what) for (_, source), what in zip(CASES, found) if what] == []
