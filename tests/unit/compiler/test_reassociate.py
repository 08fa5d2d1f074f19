"""Mesa's GLSL tree rebalancing (compiler/reassociate.py). The shapes were measured on llvmpipe 22.3: sums of
the first n of 16 smooth varyings (n = 4..15), v0+v1+v2+v3+0.125, 0.125+v0+..+v3 and v3+v2+v1+gl_FragCoord.x
matched these groupings bit for bit on all 1,707 fragments of a two-triangle scene (left-to-right: 392 to 865
mismatches each; plain pairwise grouping: mismatches for n = 5, 9, 10, 11, 13)."""
import ast

from pipeline.compiler.reassociate import rebalance


def _grouping(expression, parameters="a: float, b: float, c: float, d: float, e: float, v: vec3, w: vec3"):
    tree = rebalance(ast.parse(f"def f({parameters}):\n    return {expression}\n"))
    node = tree.body[0].body[0].value

    def show(n):
        if isinstance(n, ast.BinOp):
            return f"({show(n.left)}{'*' if isinstance(n.op, ast.Mult) else '+'}{show(n.right)})"
        return ast.unparse(n)
    return show(node)


def test_day_stout_warren_shapes():
    names = [f"x{k}" for k in range(16)]
    parameters = ", ".join(f"{n}: float" for n in names)
    assert _grouping(" + ".join(names[:4]), parameters) == "((x0+x1)+(x2+x3))"
    assert _grouping(" + ".join(names[:5]), parameters) == "((x0+x1)+((x2+x3)+x4))"
    assert _grouping(" + ".join(names[:15]), parameters) == (
        "((((x0+x1)+(x2+x3))+((x4+x5)+(x6+x7)))+(((x8+x9)+(x10+x11))+((x12+x13)+x14)))")


def test_what_qualifies():
    assert _grouping("a + b + c") == "((a+b)+c)"                        # two operator nodes: kept
    assert _grouping("a * b * c * d") == "((a*b)*(c*d))"
    assert _grouping("a + b + c + d * e") == "(((a+b)+c)+(d*e))"         # another operator inside
    assert _grouping("a + b + c + d + d * e") == "(((a+b)+(c+d))+(d*e))"  # but its operand qualifies
    assert _grouping("a + 1.0 + b + 2.0") == "(((a+1.0)+b)+2.0)"        # two constants
    assert _grouping("v + a + b + c") == "((v+a)+(b+c))"                # every node vec3
    assert _grouping("a + b + v + w") == "(((a+b)+v)+w)"                # a float node and vec3 nodes
    assert _grouping("a + b + c + v[0]") == "(((a+b)+c)+v[0])"          # a subscript
    assert _grouping("a + b + c + unknown") == "(((a+b)+c)+unknown)"    # a type not evident
