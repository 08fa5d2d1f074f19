"""The depth functions."""
from pipeline.fragment import depth_test


def test_depth_functions():
    expected = {"0": (0, 0, 0), "<": (1, 0, 0), "==": (0, 1, 0), "<=": (1, 1, 0), ">": (0, 0, 1),
                "!=": (1, 0, 1), ">=": (0, 1, 1), "1": (1, 1, 1)}
    for name, results in expected.items():
        got = tuple(int(depth_test.passes(depth_test.FUNCTIONS[name], z, 5)) for z in (4, 5, 6))
        assert got == results, name
