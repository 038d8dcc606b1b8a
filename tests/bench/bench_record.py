"""What every benchmark result file starts with: the bench's name, the commit it measured (with
"+dirty" for uncommitted changes to tracked files), the machine and the date; and where it goes
(tests/bench/results/NAME.json)."""
import json
import os
import platform
import subprocess


def _run(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True).stdout.strip()


def header(bench):
    dirty = _run("git", "status", "--porcelain", "--untracked-files=no")
    return {"bench": bench, "commit": _run("git", "rev-parse", "--short", "HEAD") + ("+dirty" if dirty else ""),
            "machine": f"{platform.node()} {os.cpu_count()} cores", "date": _run("date", "-u", "+%Y-%m-%dT%H:%MZ")}


def write(record):
    os.makedirs("tests/bench/results", exist_ok=True)
    with open(f"tests/bench/results/{record['bench']}.json", "w") as f:
        json.dump(record, f, indent=1)
