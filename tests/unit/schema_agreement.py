#!/usr/bin/env python3
"""The C++ validator and the published JSON Schemas agree.

Usage: schema_agreement.py SOURCE_DIR BUILD_DIR

1. Every job in tests/data/jobs/good/ is accepted, and every job in
   tests/data/jobs/bad/ is rejected, by both `rheosweep-worker validate`
   (exit 0 / exit 2 with a one-line reason naming the field) and an
   independent validator (python3-jsonschema, Draft 2020-12) on
   schemas/job.schema.json.
2. Results produced by real small runs (converged or budget-exhausted,
   unstable, integrate-only) validate against schemas/result.schema.json.
"""
import json
import os
import subprocess
import sys
import tempfile

from jsonschema import Draft202012Validator

src, build = sys.argv[1], sys.argv[2]
worker = os.path.join(build, "worker", "rheosweep-worker")
failures = []


def load(path):
    with open(path) as f:
        return json.load(f)


job_schema = load(os.path.join(src, "schemas", "job.schema.json"))
result_schema = load(os.path.join(src, "schemas", "result.schema.json"))
Draft202012Validator.check_schema(job_schema)
Draft202012Validator.check_schema(result_schema)
job_validator = Draft202012Validator(job_schema)


def result_validator():
    # result.schema.json refers to job.schema.json by its $id.
    try:
        from referencing import Registry, Resource
        registry = Registry().with_resource(job_schema["$id"], Resource.from_contents(job_schema))
        return Draft202012Validator(result_schema, registry=registry)
    except ImportError:  # jsonschema < 4.18 (Debian 12 ships 4.10)
        from jsonschema import RefResolver
        resolver = RefResolver.from_schema(result_schema, store={job_schema["$id"]: job_schema})
        return Draft202012Validator(result_schema, resolver=resolver)


# 1. The corpus.
corpus = os.path.join(src, "tests", "data", "jobs")
counts = {"good": 0, "bad": 0}
for verdict in ("good", "bad"):
    folder = os.path.join(corpus, verdict)
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".json"):
            continue
        path = os.path.join(folder, name)
        counts[verdict] += 1
        proc = subprocess.run([worker, "validate", path], capture_output=True, text=True)
        cpp_ok = proc.returncode == 0
        errors = list(job_validator.iter_errors(load(path)))
        schema_ok = not errors
        want_ok = verdict == "good"
        if proc.returncode not in (0, 2):
            failures.append(f"{verdict}/{name}: validate exited {proc.returncode}: {proc.stderr.strip()}")
        if cpp_ok != want_ok:
            failures.append(f"{verdict}/{name}: C++ validator says {'ok' if cpp_ok else proc.stderr.strip()}")
        if schema_ok != want_ok:
            failures.append(f"{verdict}/{name}: schema says {'ok' if schema_ok else errors[0].message}")
        if not cpp_ok:
            lines = proc.stderr.splitlines()
            if len(lines) != 1 or not (lines[0].startswith("job") or lines[0].startswith(path)):
                failures.append(f"{verdict}/{name}: reason is not one line naming the field: {proc.stderr!r}")
if counts["good"] < 5 or counts["bad"] < 10:
    failures.append(f"corpus too small: {counts}")

# 2. Real results.
validator = result_validator()
job = os.path.join(corpus, "good", "demo.json")
runs = {
    "measured": ["--set", "n=64", "--set", "rate=0.01", "--set", "run.strain_max=1",
                 "--set", "run.strain_transient_min=0.2"],
    "unstable": ["--set", "n=64", "--set", "phi=0.85", "--set", "rate=0.01", "--set", "numerics.dt=1",
                 "--set", "run.strain_max=1", "--set", "run.strain_transient_min=0.2"],
    "integrate_only": ["--set", "n=64", "--set", "rate=0.01", "--set", "run.strain_max=0.3",
                       "--set", "run.strain_transient_min=0", "--set", "observables=[]"],
    # The planned rule's end (docs/result.md, "How a run ends", step 7).
    "planned": ["--set", "n=64", "--set", "phi=0.8", "--set", "seed=5", "--set", "rate=0.01",
                "--set", "run.strain_max=100", "--set", "run.strain_transient_min=0.5", "--set", "run.rel_error=0.03",
                "--set", "run.sample_strain=0.01", "--set", "run.stopping=planned", "--set", "observables=flow"],
}
want_status = {"measured": ("converged", "budget_exhausted"), "unstable": ("unstable",),
               "integrate_only": ("budget_exhausted",), "planned": ("planned_length",)}
with tempfile.TemporaryDirectory() as tmp:
    for label, sets in runs.items():
        out = os.path.join(tmp, label + ".json")
        proc = subprocess.run([worker, "run", job, "--out", out] + sets, capture_output=True, text=True)
        if not os.path.exists(out):
            failures.append(f"run {label}: no result (exit {proc.returncode}): {proc.stderr.strip()}")
            continue
        result = load(out)
        if result["status"] not in want_status[label]:
            failures.append(f"run {label}: status {result['status']} ({result.get('reason', '')})")
        for e in validator.iter_errors(result):
            failures.append(f"run {label}: result does not match the schema at "
                            f"{'/'.join(map(str, e.absolute_path))}: {e.message}")
        if label == "planned":
            # The schema ties planned_length to the planned rule: without
            # run.stopping in the job echo it must refuse the result.
            spoiled = json.loads(json.dumps(result))
            del spoiled["job"]["run"]["stopping"]
            if not list(validator.iter_errors(spoiled)):
                failures.append("run planned: the schema accepts planned_length for a sequential job")
        if label == "measured" and len(result["observables"]) < 21:
            failures.append(f"run {label}: only {len(result['observables'])} observables")

for f in failures:
    print("FAIL", f)
print(f"{counts['good']} good and {counts['bad']} bad jobs, {len(runs)} results checked; {len(failures)} failures")
sys.exit(1 if failures else 0)
