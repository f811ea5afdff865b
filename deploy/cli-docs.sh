#!/usr/bin/env bash
# Writes docs/cli.md to stdout: the command-line reference of both binaries,
# from the CLI11 definitions they parse with (`--help-markdown`), after a
# short fixed introduction. `cmake --build build --target cli_docs` rewrites
# docs/cli.md with it; tests/unit/cli_docs.sh fails when the committed file
# differs from what the binaries say.
#   deploy/cli-docs.sh [BUILD_DIR]      (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
cat <<'MD'
# Command line reference

Generated from the binaries' own option definitions by `deploy/cli-docs.sh`
(`cmake --build build --target cli_docs`); do not edit by hand.

Exit codes, every command: 0 done; 2 bad input (one line on stderr naming the
field and what is allowed, nothing written); 1 a failure (the store, a file, a
socket); `rheosweep-worker run` also 1 for an `unstable` or `invalid` result
and 3 when an output could not be written (docs/result.md). A misspelt
command or option gets the closest known one ("did you mean --rate?").

Endpoints are `tcp://HOST:PORT` or `ipc://PATH`. A host name is resolved (a
bind uses its address); one that does not resolve, or an endpoint without a
scheme, is refused in one line saying what to write instead.

`rheosweep results` columns, in csv and json: `job_id sweep phi rate state
attempt status reason strain steady_state_strain steps wall_s
particle_steps_per_s target_met n seed mu dt`, then `NAME NAME_err NAME_n_eff`
for every observable (the headline ones always, then every other one a job
measured, docs/result.md), then `provenance.KEY` for every provenance key.
The table shows the headline ones (`job_id sweep phi rate state status strain` and
the flow-curve observables, as `run` prints at its end). `--columns` picks
and orders them in every format (`all`: every one); the table writes `NAME`
with `NAME_err` as one "mean ± err" cell and leaves out columns no row has. `--phi` and
`--rate` match a value as printed (relative 5e-4) or a range `LO:HI`.

MD
"$build/scheduler/rheosweep" --help-markdown
echo
"$build/worker/rheosweep-worker" --help-markdown
