#!/usr/bin/env bash
# The repository stands on its own: no file points at the starting brief
# outside it (its four contract documents, or the shared folder beside the
# clone) and no comment cites a tracker's issue number, which a reader of a
# clone cannot open. docs/model.md states the model; README.md "Promises" the guarantees.
#   tests/unit/self_contained.sh SOURCE_DIR [BUILD_DIR]
set -euo pipefail
src=${1:?source dir}
cd "$src"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard)
else
  mapfile -t files < <(find . -type f -not -path './build*' -not -path './.git/*' | sed 's|^\./||')
fi
self=tests/unit/self_contained.sh
hits=$(for f in "${files[@]}"; do
  [[ "$f" == "$self" || ! -f "$f" ]] && continue
  case "$f" in *.png|*.svg|*.dat|*.tsv|*.csv|*.db) continue ;; esac
  grep -HnE '(MODEL|PRODUCT|STYLE|ENVIRONMENT)\.md|\.\./shared|shared/(spec|seed)|\b[Ii]ssues? #?[0-9]+\b' "$f" || true
done)
if [[ -n "$hits" ]]; then
  echo "self_contained: references outside the repository (point to a file in the repository instead):" >&2
  echo "$hits" >&2
  exit 1
fi
echo "self_contained: ${#files[@]} files, no reference outside the repository"
