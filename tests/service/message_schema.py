#!/usr/bin/env python3
"""schemas/messages.schema.json agrees with common/messages.cpp.

Usage: message_schema.py SOURCE_DIR BUILD_DIR

Every message in tests/data/messages/good/ validates against the schema and
every one in tests/data/messages/bad/ does not (python3-jsonschema, Draft
2020-12). The C++ validator is checked on the same corpus by
service_test_messages, so the two agree on every case in it.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "pylib"))
from message_validator import load, make_validator  # noqa: E402

src = sys.argv[1]
validator = make_validator(src)

failures = []
counts = {}
for verdict in ("good", "bad"):
    folder = os.path.join(src, "tests", "data", "messages", verdict)
    names = sorted(n for n in os.listdir(folder) if n.endswith(".json"))
    counts[verdict] = len(names)
    for name in names:
        errors = list(validator.iter_errors(load(os.path.join(folder, name))))
        if verdict == "good" and errors:
            failures.append(f"good/{name}: schema rejects it: {errors[0].message[:200]}")
        if verdict == "bad" and not errors:
            failures.append(f"bad/{name}: schema accepts it")

if counts["good"] < 10 or counts["bad"] < 10:
    failures.append(f"corpus too small: {counts}")
for f in failures:
    print("FAIL:", f)
print(f"messages corpus: {counts['good']} good, {counts['bad']} bad, {len(failures)} disagreements")
sys.exit(1 if failures else 0)
