#!/usr/bin/env bash
# deploy/build.sh, demo.sh and test.sh show progress instead of looking hung:
# build.sh says each phase and passes the build tool's line per step through
# to stderr; demo.sh says what it does and how long it takes before the build
# starts, and keeps the build's lines; test.sh says when ctest starts. The
# scripts run as they are, in a copy of deploy/ whose install-deps.sh,
# cmake, ctest and worker are stand-ins that print what the real ones print.
set -euo pipefail
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tmp/root/deploy/demo" "$tmp/bin" "$tmp/build/worker"
cp "$src/deploy/build.sh" "$src/deploy/demo.sh" "$src/deploy/test.sh" "$tmp/root/deploy/"
cp "$src/deploy/demo/job.json" "$tmp/root/deploy/demo/"
printf '#!/bin/sh\nexit 0\n' >"$tmp/root/deploy/install-deps.sh"
cat >"$tmp/bin/cmake" <<'SH'
#!/bin/sh
# configure prints to stdout (build.sh silences it); --build prints ninja's steps.
case "$1" in
  --build) echo "[1/2] Building CXX object common/x.cpp.o"; echo "[2/2] Linking CXX executable worker/rheosweep-worker";;
  *) echo "-- Configuring done";;
esac
SH
printf '#!/bin/sh\necho "100%% tests passed, 0 tests failed out of 3"\n' >"$tmp/bin/ctest"
printf '#!/bin/sh\necho "status converged"\n' >"$tmp/build/worker/rheosweep-worker"
chmod +x "$tmp"/root/deploy/*.sh "$tmp"/bin/* "$tmp/build/worker/rheosweep-worker"
export PATH="$tmp/bin:$PATH" RHEO_BUILD_DIR=$tmp/build

"$tmp/root/deploy/build.sh" >"$tmp/build.out" 2>"$tmp/build.err"
for want in "build: 1/3 Debian packages" "build: 2/3 configuring" "build: 3/3 compiling" \
            "[1/2] Building CXX object" "[2/2] Linking CXX executable" "build: done in"; do
  grep -qF -- "$want" "$tmp/build.err" || fail "build.sh stderr lacks '$want': $(cat "$tmp/build.err")"
done
! grep -q "Configuring done" "$tmp/build.out" "$tmp/build.err" || fail "configure chatter is shown"

"$tmp/root/deploy/demo.sh" >"$tmp/demo.out" 2>"$tmp/demo.err"
[[ $(cat "$tmp/demo.out") == "status converged" ]] || fail "demo stdout is not the result table: $(cat "$tmp/demo.out")"
head -1 "$tmp/demo.err" | grep -q "^demo: builds rheosweep (first time about 4 min" || fail "demo does not start by saying what it does"
grep -q "about 3 s on an idle core" "$tmp/demo.err" || fail "demo does not say how long the job takes"
grep -qF "[2/2] Linking CXX executable" "$tmp/demo.err" || fail "demo hides the build's progress"
grep -q "^demo: job done in [0-9]* s" "$tmp/demo.err" || fail "demo does not say when it is done"

"$tmp/root/deploy/test.sh" >"$tmp/test.out" 2>"$tmp/test.err"
grep -q "^test: running ctest -j2" "$tmp/test.err" || fail "test.sh does not announce ctest"
grep -qF "[1/2] Building CXX object" "$tmp/test.err" || fail "test.sh hides the build's progress"
grep -q "100% tests passed" "$tmp/test.out" || fail "ctest output missing"
echo ok
