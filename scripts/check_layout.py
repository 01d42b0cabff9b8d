#!/usr/bin/env python3
"""Checks that the Rust sources keep the layout docs/architecture.md describes.

    python3 scripts/check_layout.py [--strict]

- import cycles between source files (a file's `crate::`, `super::` and `self::` paths are its
  edges; test code is left out): every cycle is an error, except those listed in ALLOWED_CYCLES
  with the reason they are kept;
- a child module that imports from its parent (`mod.rs`, or the crate root `lib.rs`): an error.
  A parent uses its children; children implement and read, and share through siblings. Test
  modules (`tests.rs`, and files declared after `#[cfg(test)]`) may use their parent;
- files longer than ~600 lines and functions longer than ~80 (the guide of issue 10): reported,
  and errors only with --strict.

Exit code 1 on an error. Run by scripts/test-all.sh.
"""

import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
CRATES = [ROOT / "crates" / "gmsm-core" / "src", ROOT / "crates" / "gmsm-mechanism" / "src", ROOT / "src", ROOT / "python" / "src"]
MAX_FILE_LINES = 600
MAX_FN_LINES = 80

# Cycles kept on purpose, as sets of files relative to the repository root, with the reason.
ALLOWED_CYCLES = {
    frozenset({"crates/gmsm-core/src/ode.rs", "crates/gmsm-core/src/march.rs"}): (
        "OdeSystem's march methods call the RK4 marchers so that each system type gets its own "
        "compiled march (a `dyn` system then costs one virtual call per march, not four per step)"
    ),
}

PATH = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
GROUP = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)*)::\{([^;]*?)\}", re.S)


def strip_comments_and_tests(text: str) -> str:
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    cut = text.find("#[cfg(test)]")
    return text if cut < 0 else text[:cut]


def module_dir(file: pathlib.Path, root: pathlib.Path) -> pathlib.Path:
    """The directory holding the module's children."""
    if file.name in ("mod.rs", "lib.rs", "main.rs") or file.parent == root and file.name == "lib.rs":
        return file.parent
    return file.parent / file.stem


def resolve(segments, start: pathlib.Path, root: pathlib.Path):
    """The file of the longest module prefix of `segments` below directory `start`."""
    best, here = None, start
    for seg in segments:
        for cand in (here / f"{seg}.rs", here / seg / "mod.rs"):
            if cand.exists():
                best = cand
                here = here / seg
                break
        else:
            break
    return best


def edges_of(file: pathlib.Path, root: pathlib.Path):
    text = strip_comments_and_tests(file.read_text())
    paths = []
    for m in GROUP.finditer(text):
        base = [s for s in m.group(2).split("::") if s]
        for item in re.split(r",", m.group(3)):
            item = item.strip().split(" as ")[0].replace("{", "").replace("}", "").strip()
            if item:
                paths.append((m.group(1), base + [s for s in item.split("::") if s]))
    for m in PATH.finditer(text):
        paths.append((m.group(1), [s for s in m.group(2).split("::") if s]))
    out = set()
    own = module_dir(file, root)
    for kind, segs in paths:
        if kind == "crate":
            start = root
        elif kind == "self":
            start = own
        else:
            start = own.parent
            while segs and segs[0] == "super":
                start, segs = start.parent, segs[1:]
        target = resolve(segs, start, root)
        if target is None:
            # An item of the module itself (crate root, parent mod.rs).
            for cand in (start / "mod.rs", start / "lib.rs", start.with_suffix(".rs")):
                if cand.exists():
                    target = cand
                    break
        if target is not None and target != file:
            out.add(target)
    return out


def test_only(file: pathlib.Path) -> bool:
    """A test module: `tests.rs`, or declared after `#[cfg(test)]` in its parent."""
    if file.name == "tests.rs":
        return True
    for parent in (file.parent / "mod.rs", file.parent / "lib.rs", file.parent.with_suffix(".rs")):
        if parent.exists() and parent != file:
            if re.search(r"#\[cfg\(test\)\]\s*(pub(\([^)]*\))?\s+)?mod\s+" + re.escape(file.stem) + r"\s*;", parent.read_text()):
                return True
    return False


def parent_of(file: pathlib.Path, root: pathlib.Path):
    """The file that declares `file`'s module: its folder's `mod.rs`, the crate root, or the
    folder's own `NAME.rs`."""
    if file.name in ("mod.rs", "lib.rs", "main.rs"):
        return None
    for cand in (file.parent / "mod.rs",) + ((root / "lib.rs",) if file.parent == root else (file.parent.with_suffix(".rs"),)):
        if cand.exists():
            return cand
    return None


def sccs(graph):
    index, low, stack, on, result, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            result.append(comp)

    sys.setrecursionlimit(10000)
    for v in list(graph):
        if v not in index:
            visit(v)
    return result


def long_functions(file: pathlib.Path):
    lines = file.read_text().splitlines()
    text_end = next((i for i, l in enumerate(lines) if l.strip() == "#[cfg(test)]"), len(lines))
    fn = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+([A-Za-z0-9_]+)")
    for i, line in enumerate(lines[:text_end]):
        m = fn.match(line)
        if not m:
            continue
        depth, started = 0, False
        for j in range(i, text_end):
            code = re.sub(r'"(\\.|[^"\\])*"', '""', re.sub(r"//.*", "", lines[j]))
            depth += code.count("{") - code.count("}")
            started = started or "{" in code
            if started and depth <= 0:
                break
            if not started and code.rstrip().endswith(";"):
                break
        else:
            j = text_end
        if started and j - i + 1 > MAX_FN_LINES:
            yield m.group(6), i + 1, j - i + 1


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--strict", action="store_true", help="sizes are errors too")
    a = p.parse_args()
    errors, notes = [], []
    for root in CRATES:
        files = sorted(root.rglob("*.rs"))
        graph = {f: edges_of(f, root) for f in files if f.name != "tests.rs"}
        for comp in sccs(graph):
            if len(comp) < 2:
                continue
            rel = frozenset(str(f.relative_to(ROOT)) for f in comp)
            if rel in ALLOWED_CYCLES:
                notes.append(f"kept cycle {sorted(rel)}: {ALLOWED_CYCLES[rel]}")
            else:
                errors.append(f"import cycle: {sorted(rel)}")
        for f in files:
            parent = parent_of(f, root)
            if parent is not None and not test_only(f) and parent in graph.get(f, ()):
                errors.append(
                    f"{f.relative_to(ROOT)} imports from its parent {parent.relative_to(ROOT)}: share through a sibling file"
                )
        for f in files:
            n = len(f.read_text().splitlines())
            rel = f.relative_to(ROOT)
            if n > MAX_FILE_LINES:
                (errors if a.strict else notes).append(f"{rel}: {n} lines (guide: {MAX_FILE_LINES})")
            for name, line, length in long_functions(f):
                (errors if a.strict else notes).append(f"{rel}:{line}: fn {name} has {length} lines (guide: {MAX_FN_LINES})")
    for n in notes:
        print(f"note: {n}")
    for e in errors:
        print(f"error: {e}")
    print("layout: ok" if not errors else f"layout: {len(errors)} error(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
