#!/usr/bin/env bash
# Rewrites the parameter reference of docs/scenarios.md (between its "ctp params" markers) from
# `ctp params`, which prints it from the parameter declarations. Run after changing a declaration.
#   bash scripts/update_param_docs.sh [BUILD_DIR]      (default build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
cmake --build "$build" --target ctp >/dev/null
tables=$("$build/ctp" params)
/usr/bin/python3 - "$tables" <<'PY'
import sys, pathlib
doc = pathlib.Path("docs/scenarios.md")
text = doc.read_text()
begin, end = "<!-- ctp params: begin -->\n", "<!-- ctp params: end -->"
a, b = text.index(begin) + len(begin), text.index(end)
doc.write_text(text[:a] + sys.argv[1].rstrip("\n") + "\n\n" + text[b:])
PY
echo "docs/scenarios.md: parameter reference updated"
