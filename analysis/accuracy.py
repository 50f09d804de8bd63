#!/usr/bin/env python3
"""Figures of what accuracy costs in time, from `hrad accuracy ... --out DIR`.

    /usr/bin/python3 analysis/accuracy.py DIR... [--out FIGDIR]

Reads DIR/accuracy.json and writes, PNG and SVG (default into DIR/figures), for the L1
error of the surfaces' averages and, against a converged reference, also pointwise
(files with the suffix _pointwise):
  accuracy_time      error against wall time, one curve per order (epsilon along each), and
                     the Pareto front over all of them;
  accuracy_elements  error against the element count, one curve per order.
The error is the area-weighted L1 radiosity error relative to the reference's L1 norm: of
the surfaces' averages, or over fixed sample points of every patch (errors that cancel in a
surface's average still count there). A dotted line marks what the reference resolves (its stated error, or its
distance to its own check solve). Every point is measured; the title says on which machine
and against which reference. Prints, per order, the cheapest point reaching 1 % and 0.1 %.
Points solved with several visibility seeds (`--visibility-seeds N`) carry a bar from the
smallest to the largest error over the seeds: the rays' noise.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}


def load(directory):
    path = os.path.join(directory, "accuracy.json")
    try:
        with open(path) as f:
            data = json.load(f)
        points = [p for p in data["points"] if p.get("error") is not None]
        return data, points
    except (OSError, ValueError, KeyError) as err:
        sys.exit(f"accuracy.py: {path}: not an accuracy summary ({err})")


def metrics(points):
    """l1 always; pointwise_l1 too where every point has it (converged reference)."""
    if all("pointwise_l1" in p["error"] for p in points):
        return ["l1", "pointwise_l1"]
    return ["l1"]


def resolution(data, key):
    ref = data["reference"]
    if ref["kind"] == "exact":
        return None
    return ref.get("check", {}).get("error", {}).get(key)


def cheapest(points, key, target):
    """Per order, the fastest point whose error is at most target."""
    best = {}
    for p in points:
        if p["error"][key] <= target:
            o = p["order"]
            if o not in best or p["wall_seconds"] < best[o]["wall_seconds"]:
                best[o] = p
    return best


def pareto(points, key):
    """The points no other point beats in both time and error, by time."""
    front, best = [], float("inf")
    for p in sorted(points, key=lambda p: (p["wall_seconds"], p["error"][key])):
        if p["error"][key] < best:
            front.append(p)
            best = p["error"][key]
    return front


def title(data, what):
    ref = data["reference"]
    against = "exact answer" if ref["kind"] == "exact" else (
        f"converged reference (order {ref['settings']['order']}, "
        f"epsilon {ref['settings']['epsilon']:g})")
    return (f"{data['scene']}: {what}\nmeasured on {data['machine'].get('name', '?')}, "
            f"error against the {against}")


def draw(data, points, key, x_key, x_label, name, out, front=False):
    fig, ax = plt.subplots(figsize=(7, 5))
    for order in sorted({p["order"] for p in points}):
        pts = sorted((p for p in points if p["order"] == order), key=lambda p: p["epsilon"],
                     reverse=True)
        xs = [p[x_key] for p in pts]
        ys = [max(p["error"][key], 1e-9) for p in pts]
        ax.plot(xs, ys, "o-", color=COLOURS.get(order), label=f"order {order}")
        spread = [p.get("error_over_seeds", {}).get(key) for p in pts]
        if any(spread):
            bars = [(x, y, s) for x, y, s in zip(xs, ys, spread) if s]
            ax.errorbar([b[0] for b in bars], [b[1] for b in bars],
                        yerr=[[max(b[1] - max(b[2]["min"], 1e-9), 0) for b in bars],
                              [max(b[2]["max"] - b[1], 0) for b in bars]],
                        fmt="none", ecolor=COLOURS.get(order), elinewidth=1, capsize=3,
                        alpha=0.7)
        for p, x, y in zip(pts, xs, ys):
            ax.annotate(f"{p['epsilon']:g}", (x, y), textcoords="offset points", xytext=(4, 4),
                        fontsize=7, color=COLOURS.get(order))
    if front:
        f = pareto(points, key)
        ax.plot([p[x_key] for p in f], [max(p["error"][key], 1e-9) for p in f], "k--",
                linewidth=1, label="Pareto front")
    res = resolution(data, key)
    if res:
        ax.axhline(res, color="grey", linestyle=":", linewidth=1,
                   label="reference vs its check solve")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(x_label)
    ax.set_ylabel("L1 radiosity error (relative, "
                  + ("pointwise" if key == "pointwise_l1" else "surface averages") + ")")
    ax.grid(True, which="both", alpha=0.3)
    seeds = max((p.get("error_over_seeds", {}).get("seeds", 1) for p in points), default=1)
    if seeds > 1:
        ax.plot([], [], " ", label=f"bars: min-max over {seeds} visibility seeds")
    ax.legend()
    what = "error versus solve time" if x_key == "wall_seconds" else "error versus elements"
    if key == "pointwise_l1":
        what += " (pointwise)"
    ax.set_title(title(data, what), fontsize=9)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=120)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", metavar="DIR")
    ap.add_argument("--out", help="figure directory (one DIR only; default DIR/figures)")
    args = ap.parse_args(argv[1:])
    if args.out and len(args.dirs) > 1:
        sys.exit("accuracy.py: --out takes one DIR")
    for d in args.dirs:
        figures(d, args.out or os.path.join(d, "figures"))
    return 0


def figures(directory, out):
    data, points = load(directory)
    if not points:
        sys.exit(f"accuracy.py: {directory}: no finished points with an error to draw")
    os.makedirs(out, exist_ok=True)
    print(f"{data['scene']} ({directory}):")
    for key in metrics(points):
        suffix = "" if key == "l1" else "_pointwise"
        draw(data, points, key, "wall_seconds", "solve time (s, median)",
             "accuracy_time" + suffix, out, front=True)
        draw(data, points, key, "elements", "elements", "accuracy_elements" + suffix, out)
        print(f"accuracy.py: wrote accuracy_time{suffix} and accuracy_elements{suffix} "
              f"(.png, .svg) to {out}")
        crossover(points, key)


def crossover(points, key):
    for target in (1e-2, 1e-3):
        best = cheapest(points, key, target)
        cells = ", ".join(f"order {o}: {p['wall_seconds']:.3g} s (epsilon {p['epsilon']:g}, "
                          f"{p['elements']} elements)" for o, p in sorted(best.items()))
        print(f"cheapest to {key} <= {target:g}: {cells or 'none reached it'}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
