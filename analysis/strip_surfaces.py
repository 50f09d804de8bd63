#!/usr/bin/python3
"""Copy a sweep directory for committing, with each run's per-surface list left out.

    /usr/bin/python3 analysis/strip_surfaces.py SWEEP_DIR DEST_DIR

Copies summary.json and plan.json as they are (the summary's answer deviations were computed
from the full runs) and every runs/*.json without its "surfaces" (an office-floor run is
2.5 MB with them, 40 KB without). Figures are drawn from the summary, so
`analysis/figures.py DEST_DIR` works on the copy.
"""
import json
import os
import shutil
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2].strip())
    src, dst = sys.argv[1], sys.argv[2]
    if not os.path.isfile(os.path.join(src, "summary.json")):
        sys.exit(f"strip_surfaces: {src}: no summary.json (not a finished sweep)")
    os.makedirs(os.path.join(dst, "runs"), exist_ok=True)
    for name in ("summary.json", "plan.json"):
        if os.path.isfile(os.path.join(src, name)):
            shutil.copyfile(os.path.join(src, name), os.path.join(dst, name))
    count = 0
    for name in sorted(os.listdir(os.path.join(src, "runs"))):
        if not name.endswith(".json"):
            continue
        with open(os.path.join(src, "runs", name)) as f:
            run = json.load(f)
        run.pop("surfaces", None)
        with open(os.path.join(dst, "runs", name), "w") as f:
            json.dump(run, f, indent=1)
            f.write("\n")
        count += 1
    print(f"strip_surfaces: {count} runs copied to {dst} without their surfaces", file=sys.stderr)


if __name__ == "__main__":
    main()
