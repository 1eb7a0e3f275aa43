#!/usr/bin/env python3
"""Module docs that docs.rs shows: every module with more than a short `//!` summary must be
reachable by a public path (`pub mod` all the way from the crate root), or its text belongs on
public items. Private modules may keep a summary of at most MAX_PRIVATE lines for developers.

Also: no doc comment may point readers at "the module docs" of a module that is not public.
Run by `.ci/run`; exits 1 listing each offence as FILE: message.
"""
import pathlib
import re
import sys

MAX_PRIVATE = 3
ROOT = pathlib.Path(__file__).resolve().parent.parent
DECL = re.compile(r"^(\s*)(pub(?:\([^)]*\))?\s+)?mod\s+([a-z_][a-z0-9_]*)\s*;", re.M)


def module_file(parent: pathlib.Path, name: str, path_attr: str | None) -> pathlib.Path | None:
    base = parent.parent if parent.name in ("lib.rs", "main.rs", "mod.rs") else parent.with_suffix("")
    if path_attr:
        return parent.parent / path_attr
    for cand in (base / f"{name}.rs", base / name / "mod.rs"):
        if cand.exists():
            return cand
    return None


def walk(file: pathlib.Path, public: bool, out: list):
    text = file.read_text()
    out.append((file, public, text))
    for m in DECL.finditer(text):
        before = text[: m.start()].rstrip().splitlines()[-3:]
        attrs = " ".join(l.strip() for l in before if l.strip().startswith("#["))
        if "cfg(test)" in attrs or "cfg(doctest)" in attrs:
            continue
        path_attr = re.search(r'#\[path\s*=\s*"([^"]+)"\]', attrs)
        vis = (m.group(2) or "").strip()
        child = module_file(file, m.group(3), path_attr.group(1) if path_attr else None)
        if child is None:
            continue
        walk(child, public and vis == "pub", out)


def main() -> int:
    roots = [ROOT / "src" / "lib.rs"] + sorted(ROOT.glob("crates/*/src/lib.rs"))
    errors = []
    for root in roots:
        files: list = []
        walk(root, True, files)
        for file, public, text in files:
            docs = [l for l in text.splitlines() if l.lstrip().startswith("//!")]
            rel = file.relative_to(ROOT)
            if not public and len(docs) > MAX_PRIVATE:
                errors.append(
                    f"{rel}: {len(docs)} lines of module docs in a module no public path reaches "
                    f"(make it `pub mod`, or move the text onto public items and keep at most "
                    f"{MAX_PRIVATE} lines)"
                )
            for n, line in enumerate(text.splitlines(), 1):
                s = line.strip()
                if (s.startswith("///") or s.startswith("//!")) and re.search(
                    r"\bsee the module(?:'s)? docs?\b(?!\s*\(|\]\()", s, re.I
                ):
                    errors.append(f"{rel}:{n}: 'see the module docs' without a link to them")
    for e in errors:
        print(e)
    if errors:
        print(f"{len(errors)} documentation problem(s)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
