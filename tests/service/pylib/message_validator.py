"""The JSON Schema validator of protocol messages (schemas/messages.schema.json
with the job and result schemas it refers to), shared by the service tests
written in Python. A message is checked as {"command", "body", "blob"}.
Not a test itself: the test glob takes tests/service/*.py only.
"""
import json
import os

from jsonschema import Draft202012Validator


def load(path):
    with open(path) as f:
        return json.load(f)


def make_validator(src):
    schemas = {name: load(os.path.join(src, "schemas", name + ".schema.json")) for name in ("messages", "job", "result")}
    for s in schemas.values():
        Draft202012Validator.check_schema(s)
    try:
        from referencing import Registry, Resource
        registry = Registry().with_resources([(s["$id"], Resource.from_contents(s)) for s in schemas.values()])
        return Draft202012Validator(schemas["messages"], registry=registry)
    except ImportError:  # jsonschema < 4.18 (Debian 12 ships 4.10)
        from jsonschema import RefResolver
        resolver = RefResolver.from_schema(schemas["messages"], store={s["$id"]: s for s in schemas.values()})
        return Draft202012Validator(schemas["messages"], resolver=resolver)
