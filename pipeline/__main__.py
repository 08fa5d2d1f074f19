"""`python -m pipeline SUBCOMMAND ...`: a small dispatcher.

Each subcommand lives in its own module exposing
``configure_parser(argparse.ArgumentParser)`` and ``run(args) -> int`` (the
exit status); its docstring is its --help. To add one, add it to SUBCOMMANDS.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

# name -> (module, one-line help)
SUBCOMMANDS = {
    "compare": ("pipeline.tools.compare", "draw a scene on the emulator and on OpenGL and compare"),
    "explain": ("pipeline.tools.explain", "list every fragment that reached one pixel of a scene, and what became of it"),
    "fuzz": ("pipeline.tools.fuzz", "draw random scenes on both and shrink any that differ"),
    "fuzz-shaders": ("pipeline.tools.shader_fuzz", "compile, refuse and draw random shader programs in one process"),
    "fuzz-expressions": ("pipeline.tools.expression_fuzz", "random expressions on both pipelines and in debug mode, bit for bit"),
    "fuzz-textures": ("pipeline.tools.texture_fuzz", "random textures, states and lookups on both pipelines and in debug mode, bit for bit"),
    "fuzz-states": ("pipeline.tools.state_fuzz", "random framebuffers of mixed formats and fixed-function state on both, shrinking any that differ"),
    "view": ("pipeline.tools.viewer", "a window with both pipelines' images and their difference, redrawn as the scene is edited"),
    "glsl": ("pipeline.tools.translate", "print the GLSL translation of a pair of Python shaders"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m pipeline")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module_name, help_text) in SUBCOMMANDS.items():
        module = importlib.import_module(module_name)
        p = sub.add_parser(name, help=help_text, description=module.__doc__,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        module.configure_parser(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args._run(args))
    except BrokenPipeError:   # the output piped into a command that stopped reading (`| head`): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # (Python's recipe: flushing at exit
        return 0                                                         # would raise again)


if __name__ == "__main__":
    sys.exit(main())
