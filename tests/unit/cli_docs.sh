#!/usr/bin/env bash
# docs/cli.md is what the binaries' own option definitions say
# (deploy/cli-docs.sh): a changed option without the regenerated file fails.
set -euo pipefail
src=$1 build=$2
diff -u "$src/docs/cli.md" <(bash "$src/deploy/cli-docs.sh" "$build") >&2 ||
  { echo "FAIL: docs/cli.md is out of date: cmake --build build --target cli_docs" >&2; exit 1; }
echo ok
