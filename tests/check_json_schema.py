"""Validates TOML manifests (read with tomllib, i.e. their TOML->JSON form) against a JSON Schema."""
import json
import sys
import tomllib

import jsonschema

schema = json.load(open(sys.argv[1]))
jsonschema.Draft7Validator.check_schema(schema)
for path in sys.argv[2:]:
    with open(path, "rb") as f:
        jsonschema.validate(tomllib.load(f), schema)
    print(path, "ok")
