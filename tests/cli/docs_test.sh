#!/usr/bin/env bash
# tests/cli/docs_test.sh BIN SOURCE_DIR — docs/scenarios.md is exactly what `infobot list
# --markdown` prints from the registered tables: the page can never drift from the code.
set -u
bin=$1
src=$2
out=$(mktemp)
trap 'rm -f "$out"' EXIT
if ! "$bin" list --markdown >"$out"; then
  echo "FAIL docs: infobot list --markdown failed"
  exit 1
fi
if ! diff -u "$src/docs/scenarios.md" "$out"; then
  echo "FAIL docs/scenarios.md is stale (diff above: - the file, + the tables); regenerate it with"
  echo "     build/infobot list --markdown > docs/scenarios.md"
  exit 1
fi
echo "docs: docs/scenarios.md matches the registered tables"
