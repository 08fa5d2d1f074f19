"""Shader errors: the exception, and Numba's errors cut down to the user's file, line, source and reason."""
import inspect
import linecache
import os
import re


class ShaderCompileError(Exception):
    """A shader that cannot be compiled or linked; the message names the file, line and problem."""


_REASONS = [r"raised a specific error:\s*\n\s*(?:\w+Error: )?(.+)", r"(Untyped global name .+)",
            r"NameError: (.+)", r"(Unknown attribute .+)", r"(No implementation of function .+)",
            r"(Cannot unify .+)", r"(Invalid use of .+)"]


def located(function, line, kind, reason):
    """A message naming the file, the line, the function and the reason, with the source line."""
    filename = function.__code__.co_filename
    where = f"in {kind} shader" if kind in ("vertex", "fragment") else "in helper function"
    return (f"{filename}:{line}: {where} {function.__qualname__}: {reason}\n"
            f"    {linecache.getline(filename, line).strip()}")


def explain(error, program):
    """A Numba error raised while compiling the program's loops, as the user's file:line: reason."""
    text = str(error)
    files = {program.vertex.function.__code__.co_filename, program.fragment.function.__code__.co_filename}
    location = None
    for match in re.finditer(r'File "([^"]+)", line (\d+)|(?:Raised from|at) (\S+) \((\d+)\)', text):
        path = os.path.abspath(match.group(1) or match.group(3))
        if path in files:
            location = (path, int(match.group(2) or match.group(4)))
            break
    plain = [line.strip() for line in text.splitlines() if line.strip() and not line.startswith((" ", "\t"))
             and not line.startswith(("Failed in", "During:", "File ", "<source elided>"))]
    reason = next((m.group(1).strip() for m in (re.search(p, text) for p in _REASONS) if m),
                  plain[0] if plain else type(error).__name__)
    reason = re.sub(r"\s+", " ", re.sub(r"\s*Raised from \S+ \(\d+\)", "", reason))
    if location is None:
        return f"{program.vertex.function.__qualname__}/{program.fragment.function.__qualname__}: {reason}"
    path, line = location
    where = "in a helper function"
    for interface in (program.vertex, program.fragment):
        lines, first = inspect.getsourcelines(interface.function)
        if interface.function.__code__.co_filename == path and first <= line < first + len(lines):
            where = f"in {interface.kind} shader {interface.function.__qualname__}"
    return f"{path}:{line}: {where}: {reason}\n    {linecache.getline(path, line).strip()}"
