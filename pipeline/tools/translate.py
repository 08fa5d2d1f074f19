"""`python -m pipeline glsl FILE.py:vertex FILE.py:fragment`: print the GLSL 3.30 translation of a pair of
Python shaders (pipeline.glsl_source), the vertex shader first, as moderngl would be given them.

Each argument names a file and a function in it; the two may be in different files. With --out DIR the
sources go to DIR/NAME.vert and DIR/NAME.frag instead, NAME being the fragment shader's name.

Exit codes: 0 translated, 2 error (a shader the compiler refuses, a missing file or function).
"""
from __future__ import annotations

import sys
from pathlib import Path

from pipeline.compiler.errors import ShaderCompileError
from pipeline.compiler.glsl_writer import glsl_source
from pipeline.tools.scene import load_module


def configure_parser(p) -> None:
    p.add_argument("vertex", metavar="FILE.py:VERTEX", help="the vertex shader: a file and a function in it")
    p.add_argument("fragment", metavar="FILE.py:FRAGMENT", help="the fragment shader: a file and a function in it")
    p.add_argument("--out", metavar="DIR", help="write NAME.vert and NAME.frag in DIR instead of printing")


def _function(argument):
    path, _, name = argument.rpartition(":")
    if not path or not name:
        raise ValueError(f"{argument!r}: give FILE.py:FUNCTION")
    module = load_module(path)
    if not callable(getattr(module, name, None)):
        raise ValueError(f"{path} defines no function {name!r}")
    return getattr(module, name)


def run(args) -> int:
    try:
        vertex, fragment = _function(args.vertex), _function(args.fragment)
        vertex_source, fragment_source = glsl_source(vertex, fragment)
    except (ShaderCompileError, ValueError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / f"{fragment.__name__}.vert").write_text(vertex_source)
        (out / f"{fragment.__name__}.frag").write_text(fragment_source)
        print(f"wrote {out / fragment.__name__}.vert and .frag")
    else:
        print(vertex_source)
        print(fragment_source, end="")
    return 0
