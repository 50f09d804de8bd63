#!/usr/bin/python3
"""The simulation's validation table and the simulated Figure 5.1, from scripts/simulate-validate.

    /usr/bin/python3 analysis/simulation.py DIR [--out FIGDIR] [--table TABLEDIR]
        (default FIGDIR: DIR/figures; TABLEDIR: DIR)

DIR/<scene>/<variant>-<queue>/<rep>/ holds run-1.json and run-2.json (traced solves,
measured), sim-1.json (the 1-thread trace simulated at 1, 2, ... processors, calibrated on the
same scene's 2-thread trace), sim-1-cross.json (calibrated on the other scene's),
sim-1-none.json (no calibration), sim-2.json (the 2-thread trace at 2) and, for transfer with
the naive list, sim-1-as-optimized.json.
Writes TABLEDIR/validation.json and TABLEDIR/validation.md (per scene, variant and queue: measured and
simulated time at 1 and 2 threads and the errors, lock wait per class), and in FIGDIR, PNG
and SVG, every curve labelled simulated:
  fig5_1a   speed-up against the same variant on 1 thread, 1 to 64 processors: simulated
            curves (from the 1-thread trace) and the measured 1- and 2-thread points
  fig5_1b   cumulated times (complete = P*T_P, lock, corrected = complete - lock) of the
            transfer level, naive (first version) and optimized, simulated, measured points
  locks     simulated lock wait per lock class against processors, transfer level, both lists
Debian's matplotlib and numpy; the Agg backend.
"""
import argparse
import glob
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save  # noqa: E402  (analysis/figures.py: PNG and SVG, the same way)

COLOURS = {"transfer": "tab:red", "emitter": "tab:blue", "element": "tab:green"}
CLASS_COLOURS = {"task_manager": "tab:green", "sorted_list": "tab:orange", "receiver": "tab:blue",
                 "pending_lures": "tab:purple", "allocator": "tab:brown", "task_deque": "tab:pink",
                 "emitter_selection": "tab:olive"}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def lock_waits(run):
    """Measured lock wait seconds per class of a result JSON."""
    hz = run.get("cycles_per_second") or 1
    return {l["class"]: l["wait_cycles"] / hz for l in run.get("locks", [])}


def sim_at(sim, threads):
    for c in (sim or {}).get("configurations", []):
        if c.get("threads") == threads:
            return c
    return None


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def collect(directory):
    cases = []
    for case in sorted(glob.glob(os.path.join(directory, "*", "*-*"))):
        scene = os.path.basename(os.path.dirname(case))
        variant, queue = os.path.basename(case).split("-", 1)
        reps = []
        for rep in sorted(glob.glob(os.path.join(case, "*"))):
            r1, r2 = load(os.path.join(rep, "run-1.json")), load(os.path.join(rep, "run-2.json"))
            s1, s2 = load(os.path.join(rep, "sim-1.json")), load(os.path.join(rep, "sim-2.json"))
            if not (r1 and r2 and s1):
                continue
            reps.append({"run1": r1, "run2": r2, "sim1": s1, "sim2": s2,
                         "cross": load(os.path.join(rep, "sim-1-cross.json")),
                         "none": load(os.path.join(rep, "sim-1-none.json")),
                         "as_optimized": load(os.path.join(rep, "sim-1-as-optimized.json"))})
        if reps:
            cases.append({"scene": scene, "variant": variant, "queue": queue, "reps": reps})
    return cases


def validate(cases):
    rows = []
    for c in cases:
        reps = c["reps"]
        m1 = median(r["run1"]["stats"]["wall_seconds"] for r in reps)
        m2 = median(r["run2"]["stats"]["wall_seconds"] for r in reps)
        s1 = median(sim_at(r["sim1"], 1)["wall_seconds"]["median"] for r in reps)
        p2 = median(sim_at(r["sim1"], 2)["wall_seconds"]["median"] for r in reps)
        self2 = median(sim_at(r["sim2"], 2)["wall_seconds"]["median"] for r in reps if r["sim2"])
        cross2 = median(sim_at(r["cross"], 2)["wall_seconds"]["median"] for r in reps if r["cross"])
        none2 = median(sim_at(r["none"], 2)["wall_seconds"]["median"] for r in reps if r["none"])
        classes = sorted({k for r in reps for k, v in lock_waits(r["run2"]).items()})
        waits = {}
        for k in classes:
            meas = median(lock_waits(r["run2"]).get(k, 0.0) for r in reps)
            pred = median(sim_at(r["sim1"], 2)["locks"][k]["wait_seconds"] for r in reps)
            own = median(sim_at(r["sim2"], 2)["locks"][k]["wait_seconds"] for r in reps if r["sim2"])
            if max(meas or 0, pred or 0, own or 0) > 0:
                waits[k] = {"measured_2": meas, "predicted_2": pred, "simulated_2_from_2": own}
        elements = median(r["run2"]["stats"]["elements"] / r["run1"]["stats"]["elements"] - 1 for r in reps)
        rows.append({"scene": c["scene"], "variant": c["variant"], "queue": c["queue"],
                     "runs": len(reps), "measured_1": m1, "simulated_1": s1,
                     "error_1": s1 / m1 - 1, "measured_2": m2, "predicted_2": p2,
                     "error_2": p2 / m2 - 1,
                     "predicted_2_cross": cross2,
                     "error_2_cross": cross2 / m2 - 1 if cross2 else None,
                     "predicted_2_uncalibrated": none2,
                     "error_2_uncalibrated": none2 / m2 - 1 if none2 else None,
                     "simulated_2_from_2": self2,
                     "error_2_from_2": self2 / m2 - 1 if self2 else None,
                     "elements_2_vs_1": elements, "lock_wait_seconds": waits})
    return rows


def pct(x):
    return "—" if x is None else f"{100 * x:+.1f} %"


def sec(x):
    return "—" if x is None else f"{x:.3f} s"


def table(rows):
    lines = ["Times are medians over the runs; errors are simulated / measured - 1. The 2-thread "
             "predictions replay the 1-thread trace: calibrated on the same scene's 2-thread "
             "trace (own), on the other scene's (cross), or not at all (none); the last column "
             "replays the 2-thread trace itself.", "",
             "| scene | variant | queue | runs | measured 1 | simulated 1 | error | measured 2 | "
             "predicted 2, own | error | cross | error | none | error | from 2-thread trace | error |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['variant']} | {r['queue']} | {r['runs']} | "
                     f"{sec(r['measured_1'])} | {sec(r['simulated_1'])} | {pct(r['error_1'])} | "
                     f"{sec(r['measured_2'])} | {sec(r['predicted_2'])} | {pct(r['error_2'])} | "
                     f"{sec(r['predicted_2_cross'])} | {pct(r['error_2_cross'])} | "
                     f"{sec(r['predicted_2_uncalibrated'])} | {pct(r['error_2_uncalibrated'])} | "
                     f"{sec(r['simulated_2_from_2'])} | {pct(r['error_2_from_2'])} |")
    lines += ["", "Lock wait at 2 threads, seconds summed over workers: measured (the 2-thread "
              "run) / predicted from the 1-thread trace (own calibration) / simulated from the "
              "2-thread trace:", "",
              "| scene | variant | queue | class | measured | predicted | from 2-thread trace |",
              "|---|---|---|---|---|---|---|"]
    for r in rows:
        for k, v in r["lock_wait_seconds"].items():
            f = lambda x: "—" if x is None else f"{x:.4f}"  # noqa: E731
            lines.append(f"| {r['scene']} | {r['variant']} | {r['queue']} | {k} | "
                         f"{f(v['measured_2'])} | {f(v['predicted_2'])} | "
                         f"{f(v['simulated_2_from_2'])} |")
    return "\n".join(lines) + "\n"


def figures(cases, out, machine):
    wrote = []
    floor = [c for c in cases if c["scene"] == "office-floor"]
    if not floor:
        print("simulation: no office-floor case: no figures", file=sys.stderr)
        return wrote
    fig, ax = plt.subplots(figsize=(7, 5.2))
    top = 1
    for c in floor:
        rep = c["reps"][0]
        sims = rep["sim1"]["configurations"]
        t = [s["threads"] for s in sims]
        top = max(top, max(t))
        naive = c["queue"] == "naive"
        first = "first version, naive" if naive else "optimized"
        ax.plot(t, [s["speedup_vs_one_thread"] for s in sims], linestyle="--" if naive else "-",
                color=COLOURS[c["variant"]], alpha=0.6 if naive else 1.0, marker="x",
                label=f"{c['variant']}, {first} list (simulated)")
        if c["variant"] == "transfer" and rep.get("none"):
            bare = rep["none"]["configurations"]
            ax.plot([s["threads"] for s in bare], [s["speedup_vs_one_thread"] for s in bare],
                    linestyle=":", color=COLOURS[c["variant"]], alpha=0.6 if naive else 1.0,
                    label=f"transfer, {first} list (simulated, no sharing costs)")
        one = rep["run1"]["stats"]["wall_seconds"]
        ax.plot([1, 2], [1, one / rep["run2"]["stats"]["wall_seconds"]], linestyle="none",
                marker="s" if naive else "o", color=COLOURS[c["variant"]],
                alpha=0.6 if naive else 1.0)
    ax.plot([1, top], [1, top], color="black", linestyle=":", linewidth=1, label="linear")
    ax.plot([32, 32], [0.5 * 32, 0.65 * 32], color="grey", linewidth=4, alpha=0.4,
            label="paper at 32: > 50 % (first), > 65 % (optimized)")
    ax.plot([], [], linestyle="none", marker="o", color="black", label=f"measured ({machine})")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log", base=2)
    ax.set_xlabel("processors")
    ax.set_ylabel("speed-up against the same variant on 1")
    ax.set_title("Fig. 5.1a, office-floor (order 1, convergence 0.9): SIMULATED from 1-thread "
                 "traces,\nmeasured points at 1 and 2 threads", fontsize=10)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7)
    save(fig, out, "fig5_1a", wrote)

    transfer = [c for c in floor if c["variant"] == "transfer"]
    if transfer:
        fig, axes = plt.subplots(1, len(transfer), figsize=(5 * len(transfer), 4.2), squeeze=False)
        for ax, c in zip(axes[0], sorted(transfer, key=lambda c: c["queue"])):
            rep = c["reps"][0]
            sims = rep["sim1"]["configurations"]
            t = [s["threads"] for s in sims]
            for key, style in (("complete", "-"), ("lock", "--"), ("corrected", "-.")):
                ax.plot(t, [s["cumulated_seconds"][key] for s in sims], style, marker="x",
                        label=f"{key} (simulated)")
            for p, run in ((1, rep["run1"]), (2, rep["run2"])):
                wall = run["stats"]["wall_seconds"]
                lock = sum(lock_waits(run).values())
                ax.plot([p], [p * wall], "ko")
                ax.plot([p], [lock], "ks", markerfacecolor="none")
            ax.plot([], [], "ko", label="complete (measured)")
            ax.plot([], [], "ks", markerfacecolor="none", label="lock (measured)")
            ax.set_xscale("log", base=2)
            ax.set_xlabel("processors")
            ax.set_ylabel("cumulated seconds")
            ax.set_ylim(bottom=0)
            ax.set_title(f"transfer, {'first version (naive)' if c['queue'] == 'naive' else 'optimized'} list")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle("Fig. 5.1b, office-floor: cumulated times, SIMULATED (lines) and measured "
                     f"({machine}, points)", fontsize=10)
        save(fig, out, "fig5_1b", wrote)

        fig, axes = plt.subplots(1, len(transfer), figsize=(5 * len(transfer), 4.2), squeeze=False)
        for ax, c in zip(axes[0], sorted(transfer, key=lambda c: c["queue"])):
            sims = c["reps"][0]["sim1"]["configurations"]
            t = [s["threads"] for s in sims]
            classes = [k for k in sims[0]["locks"] if any(s["locks"][k]["wait_seconds"] > 0 for s in sims)]
            bottom = [0.0] * len(t)
            for k in classes:
                v = [s["locks"][k]["wait_seconds"] for s in sims]
                ax.bar([str(x) for x in t], v, bottom=bottom, label=k, color=CLASS_COLOURS.get(k))
                bottom = [b + x for b, x in zip(bottom, v)]
            idle = [s["idle_task_seconds"] for s in sims]
            ax.bar([str(x) for x in t], idle, bottom=bottom, label="idle for tasks", color="grey",
                   alpha=0.4)
            ax.set_xlabel("processors")
            ax.set_ylabel("seconds, summed over processors")
            ax.set_title(f"transfer, {c['queue']} list")
            ax.legend(fontsize=7)
        fig.suptitle("Simulated lock wait per class, office-floor (SIMULATED)", fontsize=10)
        save(fig, out, "locks", wrote)
    return wrote


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out")
    ap.add_argument("--table", help="where validation.{json,md} go (default: DIR)")
    ap.add_argument("--machine", help="label of the measured points (default: DIR's name)")
    args = ap.parse_args()
    cases = collect(args.dir)
    if not cases:
        sys.exit(f"simulation: {args.dir}: no complete case (run scripts/simulate-validate)")
    rows = validate(cases)
    tables = args.table or args.dir
    os.makedirs(tables, exist_ok=True)
    with open(os.path.join(tables, "validation.json"), "w") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(tables, "validation.md"), "w") as f:
        f.write(table(rows))
    out = args.out or os.path.join(args.dir, "figures")
    os.makedirs(out, exist_ok=True)
    wrote = figures(cases, out, args.machine or os.path.basename(os.path.normpath(args.dir)))
    print(f"simulation: wrote {tables}/validation.md and {', '.join(wrote) or 'no figures'} in {out}")


if __name__ == "__main__":
    main()
