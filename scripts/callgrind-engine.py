#!/usr/bin/env python3
"""Instructions per command of the OBJ8 engine's full evaluation and of bench_engine's
interpolate-only baseline, counted by callgrind: repeatable whatever the machine's load (the
build machine has no hardware counters, and its times move with the other builders' load).

For each model it runs that model's two benchmarks under callgrind, collecting only inside the
benchmark function, and divides the inclusive instructions of the measured function
(Evaluator::evaluate_all, interpolate_only) by its calls and by the model's commands; then the
incremental pass's instructions per call (Evaluator::evaluate_changed, one dataref of 1,000)
beside a full evaluation of that model.

    scripts/callgrind-engine.py [BUILD_DIR]      (default build-rel; needs valgrind)
"""
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

MODELS = ["LargestAnimatedCorpusFile", "Synthetic10000Blocks", "1000BlocksOneRefEach"]
MEASURED = {"InterpolateOnly": "interpolate_only(", "FullEval": "Evaluator::evaluate_all("}


def calls_and_ir(profile: Path, wanted: str):
    """Sum of calls and inclusive Ir over every call arc (cfn/calls lines) to `wanted`."""
    names, target, calls, ir, take = {}, False, 0, 0, False
    for line in profile.read_text().splitlines():
        # names are compressed: "(id) name" at first use, in fn= or cfn= lines, "(id)" after
        m = re.match(r"c?fn=\((\d+)\)\s*(.*)", line)
        if m and m.group(2):
            names[m.group(1)] = m.group(2)
        if line.startswith("cfn="):
            target = bool(m) and wanted in names.get(m.group(1), "")
        elif line.startswith("calls="):
            take = target
            if take:
                calls += int(line.split()[0][6:])
        elif take:
            ir += int(line.split()[1])
            take = False
    return calls, ir


def main():
    build = Path(sys.argv[1] if len(sys.argv) > 1 else "build-rel")
    bench = build / "bin" / "bench_engine"
    if not bench.exists():
        sys.exit(f"no {bench}: build the bench_engine target first")
    if not shutil.which("valgrind"):
        sys.exit("valgrind is not installed (apt-get install valgrind)")
    full_per_call = float("nan")
    print(f"{'model':28} {'measured':16} {'commands':>8} {'calls':>7} {'Ir/command':>11}")
    with tempfile.TemporaryDirectory() as tmp:
        for model in MODELS:
            per = {}
            for kind, fn in MEASURED.items():
                name = f"BM_{kind}_{model}"
                profile, report = Path(tmp) / f"{name}.cg", Path(tmp) / f"{name}.json"
                subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={profile}",
                                f"--toggle-collect=*{name}*", str(bench), f"--benchmark_filter=^{name}$",
                                "--benchmark_min_time=0.02", f"--benchmark_out={report}",
                                "--benchmark_out_format=json"],
                               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                runs = json.loads(report.read_text())["benchmarks"]
                if not runs or "commands" not in runs[0]:
                    print(f"{model:28} {kind:16} skipped ({runs[0].get('error_message', 'no result') if runs else 'no result'})")
                    break
                commands = int(runs[0]["commands"])
                calls, ir = calls_and_ir(profile, fn)
                per[kind] = ir / calls / commands
                print(f"{model:28} {kind:16} {commands:8} {calls:7} {per[kind]:11.1f}")
            if len(per) == 2:
                print(f"{model:28} {'ratio':16} {'':8} {'':7} {per['FullEval'] / per['InterpolateOnly']:10.2f}x")
            if model == "1000BlocksOneRefEach" and "FullEval" in per:
                full_per_call = per["FullEval"] * commands
        name = "BM_Incremental_OneOf1000Refs"
        profile = Path(tmp) / f"{name}.cg"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={profile}", f"--toggle-collect=*{name}*",
                        str(bench), f"--benchmark_filter=^{name}$", "--benchmark_min_time=0.02"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        calls, ir = calls_and_ir(profile, "Evaluator::evaluate_changed(")
        print(f"\nincremental, 1 of 1,000 datarefs: {ir / calls:.0f} Ir per call vs full {full_per_call:.0f}: "
              f"{full_per_call / (ir / calls):.0f}x")


if __name__ == "__main__":
    main()
