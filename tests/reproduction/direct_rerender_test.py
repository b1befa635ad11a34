#!/usr/bin/env python3
"""The committed docs/reproduction.md is what render.py makes from the committed compact results
(docs/reproduction/store.json, the stores' export, and docs/reproduction/direct/*.csv, the direct
runs; sections neither holds are carried in the document itself): re-rendering it from them must
give it back byte for byte, both ways render.py is run (the whole document from the export, and
the direct sections alone), so a table edited by hand, or a CSV or export changed without
re-rendering, fails here. Usage: direct_rerender_test.py SOURCE_DIR"""
import difflib
import os
import subprocess
import sys

src = sys.argv[1]
doc = os.path.join(src, "docs", "reproduction.md")
render = os.path.join(src, "docs", "reproduction", "render.py")
store = os.path.join(src, "docs", "reproduction", "store.json")
old = open(doc).read()
if not os.path.exists(store):  # the export is the document's source: without it nothing is checked
    print(f"direct_rerender_test: {store} is missing (docs/reproduction/store_export.py writes it)")
    sys.exit(1)
ways = [("--store", ["--store", store, "--keep-from", doc]), ("--direct-into", ["--direct-into", doc])]
failed = False
for name, args in ways:
    new = subprocess.run([sys.executable, render] + args, check=True,
                         capture_output=True, text=True).stdout
    if new != old:
        diff = difflib.unified_diff(old.splitlines(), new.splitlines(), "committed",
                                    f"re-rendered ({name})", lineterm="", n=1)
        print(f"docs/reproduction.md differs from its re-rendering with {name} (render it with "
              f"render.py {' '.join(a if a != doc else 'docs/reproduction.md' for a in args)} "
              "> new.md and commit it):")
        print("\n".join(list(diff)[:40]))
        failed = True
if failed:
    sys.exit(1)
print("direct_rerender_test: docs/reproduction.md re-renders byte for byte "
      f"({', '.join(n for n, _ in ways)})")
