#!/usr/bin/env python3
"""The panel file's JSON Schema (config/panel.schema.json) against real panel files.

usage: check_schema.py SCHEMA EXAMPLES_DIR FIXTURES_DIR [PANELBRIDGE]

The schema is generated from the readers' key tables (`panelbridge schema`); this runs the same
panels through both the schema and the loader (`panelbridge check`, when PANELBRIDGE is given):

- the schema is a valid draft-07 schema;
- every example panel (EXAMPLES_DIR/*.yaml) and every valid fixture (FIXTURES_DIR/valid/*.yaml)
  is accepted by both;
- every invalid fixture is rejected by `check`, and the ones whose first line is
  `# schema: invalid` by the schema too (the others hold mistakes only `check` can see:
  channels, OBJ8 text, two writers, a decimal USB id).

Panel files are read as YAML 1.2 reads them (yaml-cpp, yaml-language-server): `on`/`off`/`yes`
are text, not booleans (YAML 1.1, PyYAML's default, would turn the key `on:` into True).
Exit 0 all good, 1 a check failed, 77 python3-yaml or python3-jsonschema missing (skipped).
"""
import glob
import json
import os
import re
import subprocess
import sys

try:
    import jsonschema
    import yaml
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e} (install python3-yaml and python3-jsonschema)")
    sys.exit(77)


class Yaml12Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 core-schema booleans and floats."""


Yaml12Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag not in ("tag:yaml.org,2002:bool", "tag:yaml.org,2002:float")]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def load(path):
    with open(path, encoding="utf-8") as f:
        return yaml.load(f, Loader=Yaml12Loader)


def first_line(path):
    with open(path, encoding="utf-8") as f:
        return f.readline().strip()


def check(exe, path):
    """The exit code of `panelbridge check PATH` (None without an executable)."""
    if not exe:
        return None
    return subprocess.run([exe, "check", path], capture_output=True).returncode


def main(argv):
    if len(argv) not in (4, 5):
        print(__doc__)
        return 1
    schema_path, examples, fixtures = argv[1:4]
    exe = argv[4] if len(argv) == 5 else None
    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft7Validator.check_schema(schema)
    validator = jsonschema.Draft7Validator(schema)
    failures = 0

    accepted = sorted(glob.glob(os.path.join(examples, "*.yaml"))) + sorted(
        glob.glob(os.path.join(fixtures, "valid", "*.yaml")))
    if not accepted:
        print(f"FAIL: no example panels in {examples}")
        failures += 1
    for path in accepted:
        errors = sorted(validator.iter_errors(load(path)), key=lambda e: list(e.absolute_path))
        if errors:
            failures += 1
            print(f"FAIL: {path}: the schema rejects a valid panel:")
            for e in errors:
                print(f"    at {'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message[:300]}")
        else:
            print(f"ok:   {path}: accepted")
        if check(exe, path) not in (None, 0):
            failures += 1
            print(f"FAIL: {path}: panelbridge check rejects a valid panel")

    for path in sorted(glob.glob(os.path.join(fixtures, "invalid", "*.yaml"))):
        if check(exe, path) not in (None, 2):
            failures += 1
            print(f"FAIL: {path}: panelbridge check does not reject it (exit 2)")

    rejected = [p for p in sorted(glob.glob(os.path.join(fixtures, "invalid", "*.yaml")))
                if first_line(p) == "# schema: invalid"]
    if not rejected:
        print(f"FAIL: no invalid fixture marked '# schema: invalid' in {fixtures}/invalid")
        failures += 1
    for path in rejected:
        errors = list(validator.iter_errors(load(path)))
        if errors:
            where = "/".join(map(str, errors[0].absolute_path)) or "(top)"
            print(f"ok:   {path}: rejected at {where}")
        else:
            failures += 1
            print(f"FAIL: {path}: the schema accepts an invalid panel")

    # Every family's keys are in the schema: a key of another family is refused.
    inline = [
        ("a modbus device with keys it does not have", False,
         {"panel": "p", "devices": {"bus": {"driver": "modbus", "port": "/dev/ttyUSB0", "units": [1]}}}),
        ("a modbus device", True,
         {"panel": "p", "devices": {"bus": {"driver": "modbus", "rtu": {"port": "/dev/ttyUSB0"},
                                             "channels": [{"name": "a", "table": "coil", "address": 1}]}}}),
        ("an unknown driver", False, {"panel": "p", "devices": {"box": {"driver": "simm"}}}),
        ("a hid id as lsusb prints it", True,
         {"panel": "p", "devices": {"s": {"driver": "hid", "match": {"vid": "2341", "pid": "0x8037"}}}}),
        ("a sim device with an unknown key", False,
         {"panel": "p", "devices": {"box": {"driver": "sim", "chanels": {}}}}),
        ("a device without driver", False, {"panel": "p", "devices": {"box": {"channels": {}}}}),
        ("an animation with both anim and obj", False,
         {"panel": "p", "devices": {}, "animations": {"a": {"anim": "ANIM_begin", "obj": "x.obj"}}}),
        ("an output from a bad form", False,
         {"panel": "p", "devices": {}, "outputs": [{"from": "rpm.angle", "to": "g/s"}]}),
    ]
    for what, valid, doc in inline:
        ok = validator.is_valid(doc)
        if ok != valid:
            failures += 1
            print(f"FAIL: {what}: {'rejected' if valid else 'accepted'}")
        else:
            print(f"ok:   {what}: {'accepted' if valid else 'rejected'}")

    print(f"{len(accepted)} accepted, {len(rejected)} rejected, {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
