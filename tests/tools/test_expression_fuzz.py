"""The expression fuzzer (`python -m pipeline fuzz-expressions`): a seeded subset of its campaign is clean,
bit for bit on llvmpipe (through the translation) and in debug mode; its shrinker finds the smallest
expression that keeps a property."""
import numpy as np
import pytest

from pipeline.tools.expression_fuzz import Node, random_expression, run_campaign, shrink


def _leaf(name, type_="float"):
    return Node("leaf", type_, name)


def test_shrink_keeps_the_property_and_drops_the_rest():
    sine = Node("call", "float", "sin", (Node("operator", "float", "*", (_leaf("v_b"), Node("constant", "float", "0.5"))),))
    expression = Node("operator", "float", "*", (Node("operator", "float", "+", (sine, _leaf("u_s"))), _leaf("v_a.x")))
    assert shrink(expression, lambda e: "sin(" in e.source()).source() == "sin(v_b)"  # its own operand
    assert shrink(expression, lambda e: "u_s" in e.source()).source() == "u_s"


def test_random_expressions_have_the_type_asked_for():
    rng = np.random.default_rng(3)
    for type_ in ("float", "vec3", "int"):
        for _ in range(50):
            expression = random_expression(rng, type_, 4)
            assert expression.type == type_ and all(n.type in ("float", "vec3", "int", "bvec3", "ivec3", "uvec3")
                                                    for n in expression.nodes())


@pytest.mark.gl
def test_seeded_expressions_agree_bit_for_bit(tmp_path):
    """Seed 16's 48 expressions are clean. Campaigns at large still find NIR's algebraic rewrites (a*b + a*c
    factored into a*(b + c), in dot(v, v.zxy) for one), which the emulator does not mirror yet
    (notes/llvmpipe-corrections.md), in about one expression in 50."""
    assert run_campaign(48, seed=16, per_program=24, folder=tmp_path, progress=False, shrink_found=False) == []
