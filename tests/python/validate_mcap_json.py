"""Validates every message of an MCAP file exported by `oberon log export
--format mcap-json` against its channel's JSON Schema with the standard
`jsonschema` validator (draft 2020-12), and tries mutated copies: each
message with an extra field, and with each required field left out, in
every record it nests, must fail.

usage: validate_mcap_json.py FILE.mcap [--mutate]
Prints one JSON summary on stdout.
"""

import copy
import json
import sys

from jsonschema import Draft202012Validator
from mcap.reader import make_reader


def records(value, path=""):
    """Every JSON object inside value, with its path."""
    if isinstance(value, dict):
        yield path, value
        for k, v in value.items():
            yield from records(v, f"{path}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from records(v, f"{path}[{i}]")


def mutations(message):
    """Copies of message with one extra field or one field left out."""
    for path, _ in list(records(message)):
        extra = copy.deepcopy(message)
        target = dict(records(extra))[path]
        target["not_in_the_schema"] = 1
        yield f"extra field at {path or '.'}", extra
        for key in list(target.keys()):
            if key == "not_in_the_schema":
                continue
            missing = copy.deepcopy(message)
            del dict(records(missing))[path][key]
            yield f"missing {path}.{key}", missing


def main():
    file = sys.argv[1]
    mutate = "--mutate" in sys.argv[2:]
    validators = {}
    summary = {
        "messages": 0,
        "failures": [],
        "channels": {},
        "mutations": 0,
        "mutations_accepted": [],
    }
    with open(file, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            assert channel.message_encoding == "json", channel.message_encoding
            assert schema.encoding == "jsonschema", schema.encoding
            if schema.id not in validators:
                doc = json.loads(schema.data)
                Draft202012Validator.check_schema(doc)
                validators[schema.id] = Draft202012Validator(doc)
            validator = validators[schema.id]
            value = json.loads(message.data)
            summary["messages"] += 1
            summary["channels"].setdefault(channel.topic, schema.name)
            errors = list(validator.iter_errors(value))
            if errors and len(summary["failures"]) < 20:
                summary["failures"].append(
                    {"channel": channel.topic, "schema": schema.name,
                     "error": errors[0].message}
                )
            if mutate:
                for what, bad in mutations(value):
                    summary["mutations"] += 1
                    if validator.is_valid(bad):
                        summary["mutations_accepted"].append(
                            f"{channel.topic}: {what}")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
