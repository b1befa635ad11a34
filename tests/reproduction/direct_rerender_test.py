#!/usr/bin/env python3
"""The committed docs/reproduction.md is what render.py makes from the committed compact results
(docs/reproduction/direct/*.csv and the sections carried in the document itself): re-rendering
it with --direct-into must give it back byte for byte, so a table edited by hand, or a CSV
changed without re-rendering, fails here. Usage: direct_rerender_test.py SOURCE_DIR"""
import difflib
import os
import subprocess
import sys

src = sys.argv[1]
doc = os.path.join(src, "docs", "reproduction.md")
render = os.path.join(src, "docs", "reproduction", "render.py")
new = subprocess.run([sys.executable, render, "--direct-into", doc], check=True,
                     capture_output=True, text=True).stdout
old = open(doc).read()
if new != old:
    diff = difflib.unified_diff(old.splitlines(), new.splitlines(), "committed", "re-rendered",
                                lineterm="", n=1)
    print("docs/reproduction.md differs from its re-rendering (run render.py --direct-into "
          "docs/reproduction.md > new.md and commit it):")
    print("\n".join(list(diff)[:40]))
    sys.exit(1)
print("direct_rerender_test: docs/reproduction.md re-renders byte for byte")
