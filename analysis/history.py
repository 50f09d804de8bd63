#!/usr/bin/python3
"""The regression signals over commits, from results/history/regression.jsonl (one JSON
line per commit, appended by scripts/history), PNG and SVG.

    /usr/bin/python3 analysis/history.py [HISTORY] [--out DIR]
        (defaults: results/history/regression.jsonl, results/history/figures)

Draws, one panel per signal and one line per case, each value relative to the case's
value at the first commit that has it (1 = unchanged):
  history   instructions (cachegrind), elements, visibility rays, normalised wall time
            (wall / calibration kernel) and the 2-thread speed-ups
Commits are in file order (the order they were measured in, oldest first); the x axis
labels them by short hash. A case that failed or was absent at a commit leaves a gap.
Normalised times come from the machine named in each line: lines from other machine
classes are drawn hollow and said so in the title.
Debian's matplotlib; the Agg backend.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("instructions", "instructions (cachegrind), relative", "sequential"),
    ("elements", "elements, relative", "sequential"),
    ("visibility_rays", "visibility rays, relative", "sequential"),
    ("normalized_time", "wall / calibration kernel, relative", "sequential"),
    ("speedup", "2-thread speed-up (absolute)", "parallel"),
]


def load(path):
    lines = []
    with open(path) as f:
        for n, text in enumerate(f, 1):
            text = text.strip()
            if not text:
                continue
            try:
                lines.append(json.loads(text))
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{n}: not a JSON line ({e.msg})")
    if not lines:
        sys.exit(f"{path}: no lines")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("history", nargs="?", default="results/history/regression.jsonl")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    lines = load(a.history)
    out = a.out or os.path.join(os.path.dirname(a.history) or ".", "figures")
    os.makedirs(out, exist_ok=True)
    machines = [l.get("machine", "?") for l in lines]
    home = max(set(machines), key=machines.count)
    cases = []
    for l in lines:
        for name in l.get("cases", {}):
            if name not in cases:
                cases.append(name)
    parallel = {n for l in lines for n, c in l.get("cases", {}).items() if "speedup" in c}
    xs = list(range(len(lines)))
    fig, axes = plt.subplots(len(PANELS), 1, figsize=(11, 3.1 * len(PANELS)), sharex=True)
    for ax, (key, title, kind) in zip(axes, PANELS):
        drawn = 0
        for name in cases:
            ys, first = [], None
            for l in lines:
                v = l.get("cases", {}).get(name, {}).get(key)
                if v is None or (key == "instructions" and v == 0):
                    ys.append(None)
                    continue
                if kind == "sequential" and key != "speedup":
                    if first is None:
                        first = v
                    v = v / first if first else None
                ys.append(v)
            if all(y is None for y in ys):
                continue
            if (kind == "parallel") != (name in parallel):
                continue
            px = [x for x, y in zip(xs, ys) if y is not None]
            py = [y for y in ys if y is not None]
            ax.plot(px, py, marker="o", markersize=3, linewidth=1, label=name,
                    color=plt.cm.tab20(cases.index(name) % 20))
            for x, y in zip(px, py):
                if machines[x] != home:
                    ax.plot([x], [y], marker="o", markerfacecolor="white", color="black", markersize=5)
            drawn += 1
        ax.set_title(title + ("" if len(set(machines)) == 1 else
                              f" (hollow: not {home})"), fontsize=10)
        ax.grid(True, alpha=0.3)
        if drawn:
            ax.legend(fontsize=6, ncol=4, loc="best")
    labels = [f"{l.get('commit', '?')}\n{(l.get('commit_date') or '')[:10]}" for l in lines]
    axes[-1].set_xticks(xs)
    axes[-1].set_xticklabels(labels, fontsize=7, rotation=0)
    fig.suptitle(f"hrad regression signals over commits ({os.path.basename(a.history)}; "
                 f"times measured on {home})", fontsize=11)
    fig.tight_layout()
    for ext in ("png", "svg"):
        path = os.path.join(out, f"history.{ext}")
        fig.savefig(path, dpi=110 if ext == "png" else None)
        print(path)


if __name__ == "__main__":
    main()
