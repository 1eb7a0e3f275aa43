#!/usr/bin/env python3
"""The facade's docs (`cargo doc --no-deps -p strahl`, which docs.rs builds the same way) must
be whole: every crate is inlined under its module (`strahl::scene`, …), so every link on those
pages must stay inside `doc/strahl/` and reach a page that exists. A link rendered as literal
text or pointing at an undocumented crate is what a user of docs.rs would see broken.

Usage: check-facade-docs.py TARGET/doc. Exits 1 listing each broken link.
"""
import html
import os
import re
import sys

# rustdoc's own files beside the crates' folders.
SHARED = ("static.files", "src", "search.index", "crates.js", "help.html", "settings.html",
          "src-files.js", "search.desc", "trait.impl", "type.impl", "search-index.js")


def main() -> int:
    doc = sys.argv[1]
    facade = os.path.join(doc, "strahl")
    if not os.path.isfile(os.path.join(facade, "index.html")):
        print(f"{facade}/index.html: missing (run cargo doc --no-deps -p strahl first)")
        return 1
    bad = {}
    for d, _, files in os.walk(facade):
        for f in files:
            if not f.endswith(".html"):
                continue
            page = os.path.join(d, f)
            text = open(page, encoding="utf-8", errors="replace").read()
            # An intra-doc link rustdoc resolved but could not place renders as its source text.
            for m in re.finditer(r"\[<code>[A-Za-z_:()]+</code>\]", text):
                bad.setdefault("(unlinked) " + html.unescape(re.sub("<[^>]+>", "", m.group(0))),
                               set()).add(os.path.relpath(page, doc))
            for m in re.finditer(r'href="([^"#?]*)[^"]*"', text):
                href = html.unescape(m.group(1))
                if not href or href.startswith(("http:", "https:", "javascript:", "mailto:")) or "${" in href:
                    continue
                target = os.path.normpath(os.path.join(d, href))
                rel = os.path.relpath(target, doc)
                if rel.split(os.sep)[0] in SHARED:
                    continue
                # rustdoc links each inlined crate's sidebar to an "all items" page it does not write.
                if os.path.basename(target) == "all.html" and rel.startswith("strahl" + os.sep):
                    continue
                if not rel.startswith("strahl" + os.sep) or not os.path.exists(target):
                    bad.setdefault(rel, set()).add(os.path.relpath(page, doc))
    for target, pages in sorted(bad.items()):
        print(f"{target}: linked from {len(pages)} page(s), e.g. {sorted(pages)[0]}")
    if bad:
        print(f"{len(bad)} broken link target(s) in the facade's docs", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
