#!/usr/bin/env python3
"""Traces the differences between our Table 4 and the paper's: each experiment changes one thing
in the scenario and re-runs the full alignment sweeps of the fingers docs/reproduce-results.sh
designed, so that every per-axis rate can be read before (the `baseline` row) and after.

  docs/trace-table4.py [run ...]          (default: bracket-pfo bracket-ifm heatshield-pfo heatshield-ifm)
  FF_BIN=other-build/fingerforge docs/trace-table4.py ...
  FF_TRACE_FRESH=1 docs/trace-table4.py   (run every experiment again; by default one whose
                                           scenario and command are unchanged is kept)
  FF_TRACE_DESIGNS=0 docs/trace-table4.py (the experiments on the runs' designs only, no new designs)

Needs python3-yaml and the runs' designs in results/paper/<run>/design.json (docs/reproduce-results.sh
writes them); each experiment simulates the design's best parameters. Each experiment runs on a copy of the scenario folder (and of scenarios/common) under
results/trace/<run>/<experiment>/, so the relative paths inside the scenario stay valid; its
sweeps go to results/trace/<run>/<experiment>/alignment/. The table of every run goes to
docs/results/trace.md and the figures to docs/results/trace.json.
"""
import json
import os
import shutil
import subprocess
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("FF_BIN", os.path.join(ROOT, "build", "fingerforge"))
AXES = ["x", "y", "z", "thx", "thy", "thz"]

# The paper's Table 2 PFO optimum (bracket), in the parameters' own units.
PAPER_PFO_OPTIMUM = {"diameter": 8.53, "width": 14.50, "cutwidth": 4.72, "cutdepth": 5.42,
                     "cutangle": 71.51}

# The bracket's plate without its 2 mm pocket: the part stands on the plate's top face (z = 0).
FLAT_PLATE = "translate([-40, -40, -10]) cube([80, 80, 10]);\n"

# The heatshield's cradle with its top face at z = 4 instead of 8: the groove still cups the
# shield's curved bottom (same radius, same axis) but 4 mm less of its height.
LOW_CRADLE = """$fn = 128;
difference() {
  translate([-20, -55, -10]) cube([40, 110, 14]);
  translate([0, -60, 15]) rotate([-90, 0, 0]) cylinder(r = 15.3, h = 120);
}
"""


def paper_optimum_args():
    return [a for k, v in PAPER_PFO_OPTIMUM.items() for a in ("--param", f"{k}={v}")]


def design_args(run_dir):
    best = json.load(open(os.path.join(run_dir, "design.json")))["best_parameters"]
    return [a for k, v in sorted(best.items()) for a in ("--param", f"{k}={v!r}")]


def set_key(doc, dotted, value):
    keys = dotted.split(".")
    for k in keys[:-1]:
        doc = doc.setdefault(k, {})
    doc[keys[-1]] = value


def experiments(scenario, method):
    """(name, what changes, scenario edits {dotted key: value}, files {name: text}, args)."""
    doc = yaml.safe_load(open(os.path.join(ROOT, "scenarios", scenario, "scenario.yaml")))
    stroke = doc["gripper"]["stroke_mm"]
    rows = [
        ("baseline", "the scenario as designed", {}, {}, []),
        ("fixture-mu-0.1", "part-fixture friction 0.1 (scenario 0.4)",
         {"material.friction_object_fixture": 0.1}, {}, []),
        # with the time to come to rest after closing raised to match (1 s by default: the
        # heatshield's fingers need 3.5 s to close their 35 mm at 10 mm/s)
        ("close-10mm_s", "closing speed 10 mm/s (scenario 100), rest time-out 5 s (1)",
         {"protocol.close_speed_mm_s": 10, "protocol.rest_timeout_s": 5}, {}, []),
        ("stroke-per-finger", f"stroke {stroke} mm per finger: open gap {2 * stroke} mm",
         {"gripper.stroke_mm": 2 * stroke}, {}, []),
    ]
    if scenario == "bracket":
        # the part stands on the plate, 2 mm higher than in the pocket (the grasp is in its frame)
        p = doc["object"]["pose"]["xyz_mm"]
        rows.append(("pocket-depth-0", "the fixture's pocket 0 mm deep (scenario 2 mm)",
                     {"object.pose": {"xyz_mm": [p[0], p[1], p[2] + 2]}}, {"fixture.scad": FLAT_PLATE}, []))
        if method == "pfo":
            rows.append(("paper-optimum", "the paper's Table 2 optimum instead of ours", {}, {},
                         paper_optimum_args()))
    if scenario == "heatshield":
        rows.append(("cradle-lowered", "the cradle's top face at z = 4 mm (scenario 8)", {},
                     {"cradle.scad": LOW_CRADLE}, []))
    return rows


def designs(scenario, method):
    """The new design space and objective beside the paper's: (name, what, edits, args), each
    a fresh design of 60 evaluations of 100 grasps with the default search, then full sweeps."""
    doc = yaml.safe_load(open(os.path.join(ROOT, "scenarios", scenario, "scenario.yaml")))
    aligned = ["--objective", "aligned"]
    rows = [("design-aligned", "designed anew for the aligned share (Q breaks ties), default search",
             {}, aligned)]
    if method == "ifm":
        # The base's width free from the scenario's up to the part's face plus twice the
        # uncertainty and more (bracket wall 31 mm long, heatshield flange 100 mm: 60 caps the
        # finger's print), and a standoff of up to 5 mm; everything else as the scenario says.
        edits = {"fingers.ifm.parameters.standoff_mm": {"start": 0, "min": 0, "max": 5}}
        for side in ("left", "right"):
            base = doc["fingers"]["base"][side]
            if base["shape"] == "block":
                w = base["size_mm"][1]
                edits[f"fingers.ifm.parameters.width_{side}_mm"] = {
                    "start": w, "min": w, "max": 40 if scenario == "bracket" else 60}
        rows.append(("design-space", "base width and standoff designed too, aligned share first",
                     edits, aligned))
    if scenario == "bracket" and method == "pfo":
        rows.append(("design-paper-start", "designed as ours (Q, Nelder-Mead) from the paper's "
                     "Table 2 optimum", {}, ["--algorithm", "nelder-mead", *paper_optimum_args()]))
    return rows


def prepare(run_name, name, edits, files, command):
    """A copy of the run's scenario folder with the edits applied. Returns its folder, its
    scenario.yaml and whether a finished run of the same scenario, files and command is there
    already (kept unless FF_TRACE_FRESH=1, so that a trace interrupted or extended goes on)."""
    scenario = run_name.split("-", 1)[0]
    base = os.path.join(ROOT, "results", "trace", run_name, name)
    doc = yaml.safe_load(open(os.path.join(ROOT, "scenarios", scenario, "scenario.yaml")))
    for k, v in edits.items():
        set_key(doc, k, v)
    recipe = json.dumps({"scenario": doc, "files": files, "command": command}, sort_keys=True)
    stamp = os.path.join(base, "recipe.json")
    done = os.path.exists(os.path.join(base, "done"))
    if os.environ.get("FF_TRACE_FRESH") != "1" and done and open(stamp).read() == recipe:
        return base, os.path.join(base, scenario, "scenario.yaml"), True
    shutil.rmtree(base, ignore_errors=True)
    shutil.copytree(os.path.join(ROOT, "scenarios", scenario), os.path.join(base, scenario))
    shutil.copytree(os.path.join(ROOT, "scenarios", "common"), os.path.join(base, "common"))
    path = os.path.join(base, scenario, "scenario.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    for fname, text in files.items():
        with open(os.path.join(base, scenario, fname), "w") as f:
            f.write(text)
    with open(stamp, "w") as f:
        f.write(recipe)
    return base, path, False


def row(run_name, name, what, summary_path):
    summary = json.load(open(summary_path))
    free = summary["total"]["readings"]["free"]
    return {
        "run": run_name, "experiment": name, "what": what,
        "per_axis_success_pct": {a: summary["per_axis"][a]["readings"]["free"]["success_pct"]
                                 for a in AXES if a in summary["per_axis"]},
        "per_axis_failure_pct": {a: summary["per_axis"][a]["failure_pct"]
                                 for a in AXES if a in summary["per_axis"]},
        "total": {k: free[k] for k in ("success_pct", "misaligned_pct", "failure_pct")},
    }


def run(run_name):
    scenario, method = run_name.split("-", 1)
    fingers = os.path.join(ROOT, "results", "paper", run_name)
    if not os.path.exists(os.path.join(fingers, "design.json")):
        sys.exit(f"trace: {fingers}/design.json missing: run docs/reproduce-results.sh {run_name} first")
    out = []
    for name, what, edits, files, args in experiments(scenario, method):
        # the design's best parameters (not its STL files, whose float32 vertices move a few
        # sweep grasps across a threshold), so that the baseline is the run's own sweeps
        finger_args = ["--method", method, *(args or design_args(fingers))]
        base, path, done = prepare(run_name, name, edits, files, ["align", *finger_args])
        if not done:
            cmd = [BIN, "align", path, *finger_args, "-o", os.path.join(base, "alignment")]
            print(f"trace: {run_name} {name}: {' '.join(cmd)}", flush=True)
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            open(os.path.join(base, "done"), "w").close()
        out.append(row(run_name, name, what, os.path.join(base, "alignment", "summary.json")))
    if os.environ.get("FF_TRACE_DESIGNS", "1") != "0":
        for name, what, edits, args in designs(scenario, method):
            design_args_ = ["--method", method, "--budget", "60", "--grasps", "100", *args]
            base, path, done = prepare(run_name, name, edits, {}, ["design", *design_args_])
            if not done:
                cmd = [BIN, "design", path, *design_args_, "-o", os.path.join(base, "design")]
                print(f"trace: {run_name} {name}: {' '.join(cmd)}", flush=True)
                result = subprocess.run(cmd, check=True, capture_output=True, text=True)
                with open(os.path.join(base, "design.txt"), "w") as f:
                    f.write(result.stdout)
                open(os.path.join(base, "done"), "w").close()
            out.append(row(run_name, name, what,
                           os.path.join(base, "design", "alignment", "summary.json")))
    return out


def table(rows):
    lines = ["| run | experiment | " + " | ".join(AXES) + " | total S / M / F |",
             "|---|---|" + "---|" * len(AXES) + "---|"]
    for r in rows:
        cells = [f"{r['per_axis_success_pct'].get(a, float('nan')):.1f}" for a in AXES]
        t = r["total"]
        lines.append(f"| {r['run']} | {r['experiment']}: {r['what']} | " + " | ".join(cells)
                     + f" | {t['success_pct']:.1f} / {t['misaligned_pct']:.1f} / {t['failure_pct']:.1f} |")
    return "\n".join(lines) + "\n"


def main():
    runs = sys.argv[1:] or ["bracket-pfo", "bracket-ifm", "heatshield-pfo", "heatshield-ifm"]
    rows = [r for name in runs for r in run(name)]
    os.makedirs(os.path.join(ROOT, "docs", "results"), exist_ok=True)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    with open(os.path.join(ROOT, "docs", "results", "trace.json"), "w") as f:
        json.dump({"commit": commit, "rows": rows}, f, indent=1)
    with open(os.path.join(ROOT, "docs", "results", "trace.md"), "w") as f:
        f.write(f"Written by docs/trace-table4.py on commit {commit}: success % per sweep axis "
                "(free axes reading), full sweeps, ODE, the design's best parameters unless the "
                "experiment says otherwise.\n\n")
        f.write(table(rows))
    print(table(rows))


if __name__ == "__main__":
    main()
