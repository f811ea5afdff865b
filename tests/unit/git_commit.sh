#!/usr/bin/env bash
# The commit in the results' provenance (cmake/git_commit.cmake, run at
# build time): a clean checkout gives its HEAD, a changed tracked file adds
# "-dirty", a touched but unchanged file does not, a folder inside another
# repository and a missing git give "unknown", -DRHEO_GIT_COMMIT wins, and an
# unchanged commit leaves the header untouched (nothing rebuilds).
#   tests/unit/git_commit.sh SOURCE_DIR [BUILD_DIR]
set -euo pipefail
src=$(cd "${1:?source dir}" && pwd)
script=$src/cmake/git_commit.cmake
base=$(mktemp -d /tmp/rheo-git-commit.XXXXXX)
trap 'rm -rf "$base"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
git=$(command -v git) || fail "git not found"
named() {  # SRC [extra -D...]: the commit the script writes for SRC
  local dir=$1; shift
  cmake -DSRC="$dir" -DOUT="$base/out.h" -DGIT="$git" "$@" -P "$script"
  sed -n 's/.*kGitCommit = "\(.*\)";/\1/p' "$base/out.h"
}
repo=$base/repo
mkdir -p "$repo/sub"
(cd "$repo" && git init -q && echo a > f && echo b > sub/g && git add f sub/g &&
  git -c user.name=t -c user.email=t@t commit -qm one)
head=$(git -C "$repo" rev-parse --short=12 HEAD)

[[ $(named "$repo") == "$head" ]] || fail "clean checkout: $(named "$repo"), want $head"
before=$(stat -c %.9Y "$base/out.h")
sleep 1.1
named "$repo" >/dev/null
after=$(stat -c %.9Y "$base/out.h")
[[ $before == "$after" ]] || fail "unchanged commit rewrote the header"
touch "$repo/f"
[[ $(named "$repo") == "$head" ]] || fail "touched, unchanged file: $(named "$repo")"
echo c >> "$repo/f"
[[ $(named "$repo") == "$head-dirty" ]] || fail "changed tracked file: $(named "$repo"), want $head-dirty"
echo untracked > "$repo/new"
(cd "$repo" && git checkout -q f)
[[ $(named "$repo") == "$head" ]] || fail "an untracked file is not a change: $(named "$repo")"
[[ $(named "$repo/sub") == unknown ]] || fail "a folder inside a repository: $(named "$repo/sub")"
mkdir -p "$base/plain"
[[ $(named "$base/plain") == unknown ]] || fail "no checkout: $(named "$base/plain")"
[[ $(cmake -DSRC="$repo" -DOUT="$base/o2.h" -DGIT= -P "$script" && sed -n 's/.*= "\(.*\)";/\1/p' "$base/o2.h") == unknown ]] ||
  fail "no git: not unknown"
[[ $(named "$repo" -DFIXED=v1.2-export) == v1.2-export ]] || fail "RHEO_GIT_COMMIT did not win"
echo "git_commit: ok"
