#!/usr/bin/env python3
"""The layout of src/: which top-level module uses which, and the longest functions.

  arch.py graph          every `crate::X` reference between top-level modules (X -> Y: X uses Y)
  arch.py check [--layers|--long]
                         fail if a module uses one in a higher layer (LAYERS below, ARCHITECTURE.md),
                         or a function is over LIMIT lines with no `// long: REASON` comment right
                         above its `fn` (either check alone with the flag)
  arch.py long [N]       the N longest functions (default 15)

Rust is read as text (comments and string literals removed): good enough for `use` paths and for
brace-matched function bodies; no cargo, no dependencies, so scripts/test runs it first.
GUIDEWAY_ARCH_SRC=DIR reads DIR instead of this checkout's src/.
"""
import os
import pathlib
import re
import sys

# The tree to read: this checkout's src/, or GUIDEWAY_ARCH_SRC (tests/scripts/test_arch.sh points it
# at small fake trees to show that the check fails).
SRC = pathlib.Path(os.environ.get("GUIDEWAY_ARCH_SRC") or pathlib.Path(__file__).resolve().parents[2] / "src")
# Bottom to top: a module may use the modules of lower layers only (layer 0's members each other).
LAYERS = [
    ["error", "units", "limits"],  # vocabulary
    ["integrators", "metrics"],  # generic numerics: know nothing of the model file
    ["model"],  # the model file's types and checks
    ["guideway", "dofs", "track", "rail"],  # rail: wheel-rail contact mechanics
    ["elements"],
    ["system"],
    ["output"],
    ["interface"],  # FMI variable vocabulary shared by fmu and fmi2
    ["sim"],  # the facade
    ["sweep", "fmu", "modes", "report"],  # report: the HTML report (issue 15)
    ["fmi2"],
    ["main", "bin"],
]
LIMIT = 120


def strip(text):
    """Remove comments, string and char literals (keeping newlines, so line numbers hold)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'r(#*)"', text[i:])
            end = '"' + m.group(1)
            j = text.find(end, i + len(m.group(0)))
            j = n if j < 0 else j + len(end)
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('"' + re.sub(r"[^\n]", " ", text[i + 1:j]) + '"')
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'|'\\u\{[0-9a-fA-F]+\}'|'\\x[0-9a-fA-F]{2}'", text[i:i + 12]):
            m = re.match(r"'(\\.|[^\\'])'|'\\u\{[0-9a-fA-F]+\}'|'\\x[0-9a-fA-F]{2}'", text[i:i + 12])
            out.append("' '")
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def top(path):
    rel = path.relative_to(SRC).parts
    name = rel[0]
    return "main" if name == "main.rs" else "lib" if name == "lib.rs" else name.removesuffix(".rs")


def files():
    return sorted(p for p in SRC.rglob("*.rs"))


def without_tests(text):
    """Drop `#[cfg(test)] mod NAME { ... }` blocks: a test may use any layer to build its case."""
    while True:
        m = re.search(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)
        if not m:
            return text
        j, depth = m.end() - 1, 0
        while j < len(text):
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            if depth == 0:
                break
            j += 1
        text = text[: m.start()] + re.sub(r"[^\n]", " ", text[m.start(): j + 1]) + text[j + 1:]


def graph():
    edges = {}
    for p in files():
        me = top(p)
        if p.name.endswith("tests.rs"):
            continue  # test files (cfg(test) modules of their own) may use any layer
        text = without_tests(strip(p.read_text()))
        if me == "error":
            # The join (src/error.rs): it names every layer's error enum, `crate::X::YError`,
            # and nothing else of a layer; those names are not a dependency on the layer.
            text = re.sub(r"\bcrate::(?:\w+::)+\w*Error\b", "", text)
        used = set(re.findall(r"\bcrate::(\w+)", text))
        # `use crate::{a, b::c}` groups
        for grp in re.findall(r"\bcrate::\{([^;]*?)\};", text, re.S):
            used |= set(re.findall(r"(?:^|[,{\s])(\w+)(?=::|\s*[,}]|\s*$)", grp))
        if me in ("main", "bin"):
            used |= set(re.findall(r"\bguideway::(\w+)", text))
        for u in used:
            if u in (me, "lib", "self", "super") or not (SRC / f"{u}.rs").exists() and not (SRC / u).is_dir():
                continue
            edges.setdefault(me, {}).setdefault(u, []).append(str(p.relative_to(SRC.parent)))
    return edges


def layer_of(m):
    for i, layer in enumerate(LAYERS):
        if m in layer:
            return i
    return None


def functions():
    """(length, file:line, name, has_reason) for every fn with a body."""
    found = []
    for p in files():
        raw = p.read_text().split("\n")
        text = strip("\n".join(raw))
        lines = text.split("\n")
        pos = [0]
        for ln in lines:
            pos.append(pos[-1] + len(ln) + 1)
        for m in re.finditer(r"\bfn\s+(\w+)", text):
            # the body's opening brace: first `{` or `;` at paren/angle depth 0 after the name
            i, depth = m.end(), 0
            while i < len(text):
                c = text[i]
                if c in "([":
                    depth += 1
                elif c in ")]":
                    depth -= 1
                elif depth == 0 and c in "{;":
                    break
                i += 1
            if i >= len(text) or text[i] == ";":
                continue
            j, depth = i, 0
            while j < len(text):
                if text[j] == "{":
                    depth += 1
                elif text[j] == "}":
                    depth -= 1
                    if depth == 0:
                        break
                j += 1
            start = text.count("\n", 0, m.start()) + 1
            end = text.count("\n", 0, j) + 1
            # the reason: a `// long:` comment among the lines right above the fn (attributes and
            # doc comments in between are fine)
            k, reason = start - 2, False
            while k >= 0 and raw[k].strip().startswith(("//", "#[", "///")):
                reason |= raw[k].strip().startswith("// long:")
                k -= 1
            found.append((end - start + 1, f"{p.relative_to(SRC.parent)}:{start}", m.group(1), reason))
    return sorted(found, reverse=True)


def main():
    cmd = sys.argv[1] if len(sys.argv) > 1 else "check"
    if cmd == "graph":
        for a, deps in sorted(graph().items()):
            print(f"{a} -> {', '.join(sorted(deps))}")
    elif cmd == "long":
        n = int(sys.argv[2]) if len(sys.argv) > 2 else 15
        for length, where, name, reason in functions()[:n]:
            print(f"{length:5}  {name:32} {where}{'  (reason given)' if reason else ''}")
    elif cmd == "check":
        only = sys.argv[2] if len(sys.argv) > 2 else None
        bad = []
        for a, deps in sorted(graph().items()) if only != "--long" else []:
            la = layer_of(a)
            if la is None:
                bad.append(f"src/{a}: not in any layer of scripts/lib/arch.py (add it, and to ARCHITECTURE.md)")
                continue
            for b, where in sorted(deps.items()):
                lb = layer_of(b)
                if lb is None:
                    bad.append(f"src/{b}: not in any layer of scripts/lib/arch.py")
                elif lb > la or (lb == la and LAYERS[la] != LAYERS[0]):
                    bad.append(f"{a} (layer {la}) uses {b} (layer {lb}): {', '.join(sorted(set(where)))}")
        for length, where, name, reason in functions() if only != "--layers" else []:
            if length > LIMIT and not reason:
                bad.append(f"fn {name} is {length} lines (over {LIMIT}) with no `// long: REASON` above it: {where}")
        for b in bad:
            print("arch:", b)
        print(f"arch: {'ok' if not bad else f'{len(bad)} problem(s)'}")
        sys.exit(1 if bad else 0)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
