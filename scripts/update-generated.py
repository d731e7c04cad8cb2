#!/usr/bin/env python3
"""Rewrites what is generated from the readers' key tables and from `check` itself:

  config/panel.schema.json          <- panelbridge schema
  README.md, between the key-reference markers   <- panelbridge schema --markdown
  README.md, each ```text block after <!-- check-output: ARGS -->  <- panelbridge check ARGS

usage: scripts/update-generated.py [build/bin/panelbridge]   (run from anywhere)
tests/config/test_key_tables.cpp and test_readme.cpp fail when any of these is stale.
"""
import os
import re
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
exe = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(root, "build", "bin", "panelbridge")


def run(args):
    p = subprocess.run([exe] + args, cwd=root, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


code, schema, err = run(["schema"])
if code != 0:
    sys.exit(f"panelbridge schema failed: {err}")
with open(os.path.join(root, "config", "panel.schema.json"), "w", encoding="utf-8") as f:
    f.write(schema)

readme_path = os.path.join(root, "README.md")
with open(readme_path, encoding="utf-8") as f:
    readme = f.read()

_, reference, _ = run(["schema", "--markdown"])
readme = re.sub(r"(<!-- key-reference:begin -->\n).*?(<!-- key-reference:end -->)",
                lambda m: m.group(1) + reference.lstrip("\n") + "\n" + m.group(2), readme, flags=re.S)


def output_block(m):
    args = m.group(1).split()
    _, out, err = run(["check"] + args)
    return m.group(0)[: m.group(0).index("```text\n") + 8] + "$ panelbridge check " + " ".join(args) + "\n" + err + out + "```"


readme = re.sub(r"<!-- check-output: (.*?) -->\n```text\n.*?```", output_block, readme, flags=re.S)
with open(readme_path, "w", encoding="utf-8") as f:
    f.write(readme)
print("updated config/panel.schema.json and README.md")
