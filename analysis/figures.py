#!/usr/bin/python3
"""Figures from a sweep directory (`hrad sweep … --out DIR`), PNG and SVG.

    /usr/bin/python3 analysis/figures.py DIR [--out FIGDIR]   (default FIGDIR: DIR/figures)

Reads DIR/summary.json (and DIR/simulated/*.json, where `hrad simulate` results go) and
draws, each where the data exist (otherwise it says why and skips it):
  fig5_1a    speed-up against sequential versus threads, per variant, naive and optimized
             queue, with the ideal line; simulated entries as labelled dashed curves
  fig5_1b    the paper's cumulated times: complete = P*T_P, lock, corrected = complete - lock
  locks      lock wait per lock class, and idle time, per parallel configuration
  account    where the time went: threads x wall split into set-up, phases (transfer,
             receivers, push/pull, copy, lure merge, scheduling), lock wait, idle, barrier
  schedulers time, shots, lock and idle time, answer deviation per scheduler and thread count
  arena      element memory in use / reserved per arena and thread count
  cache      data-cache hit rates, measured (PAPI) or simulated (cachegrind, hatched)
Debian's matplotlib and numpy; the Agg backend (no display needed).
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

DEFAULTS = {"lazy_copy": "on", "lures": "on", "arena": "thread", "scheduler": "paper",
            "pin": "none", "batches": "on"}
COLOURS = {"emitter": "tab:blue", "transfer": "tab:red", "element": "tab:green",
           "sequential": "tab:grey"}


def colour(variant):
    return COLOURS.get(variant, None)


def load(directory):
    path = os.path.join(directory, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
        configs = summary["configurations"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        sys.exit(f"figures: {path}: not a sweep summary ({err})")
    simulated = [c for c in configs if c.get("simulated")]
    # Runs from different kinds of machine (a cluster's sweep) are never pooled: each
    # machine's entries get figures of their own, named and titled with the machine.
    several = len(summary.get("machines") or []) > 1
    measured = [dict(c, scene=scene_label(c, configs) +
                     (f" on {c.get('machine')}" if several and c.get("machine") else ""))
                for c in configs if not c.get("simulated")]
    for extra in sorted(glob.glob(os.path.join(directory, "simulated", "*.json"))):
        try:
            with open(extra) as f:
                data = json.load(f)
        except (OSError, ValueError) as err:
            print(f"figures: skipping {extra}: {err}", file=sys.stderr)
            continue
        entries = data.get("configurations", []) if isinstance(data, dict) else data
        simulated += [dict(e, simulated=True) for e in entries if isinstance(e, dict)]
    return summary, measured, simulated


def scene_label(c, configs):
    """The scene's name (a file's without folder and extension), with the solve settings that
    tell it apart where one scene is swept under several: each gets its own figures."""
    scene = str(c.get("scene"))
    name = os.path.splitext(os.path.basename(scene))[0] if scene.endswith(".json") else scene
    solves = [x.get("solve") or {} for x in configs if x.get("scene") == c.get("scene")]
    mine = c.get("solve") or {}
    differ = sorted(k for k in set().union(*solves) if any(x.get(k) != mine.get(k) for x in solves))
    return name + "".join(f" {k}={mine.get(k)}" for k in differ)


def num(c, *keys):
    v = c
    for k in keys:
        if not isinstance(v, dict) or k not in v:
            return None
        v = v[k]
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def defaults_only(c, but=()):
    return all(c.get(k, v) == v for k, v in DEFAULTS.items() if k not in but)


def save(fig, out, name, wrote):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=120 if ext == "png" else None,
                    bbox_inches="tight")
    plt.close(fig)
    wrote.append(name)


def skip(name, why):
    print(f"figures: skipped {name}: {why}", file=sys.stderr)


def scenes_of(configs):
    seen = []
    for c in configs:
        if c.get("scene") not in seen:
            seen.append(c.get("scene"))
    return seen


def suffix(scene, scenes):
    if len(scenes) <= 1:
        return ""
    return "-" + "".join(ch if ch.isalnum() or ch in "-." else "_" for ch in str(scene).replace(" ", "-"))


def label_of(c):
    return f"{c['variant']}, {c.get('queue', 'optimized')} queue"


def curves(configs, value, group_keys=("variant", "queue")):
    """{group: [(threads, value, config)]} over configurations with defaults elsewhere."""
    out = {}
    for c in configs:
        if c.get("variant") == "sequential" or not defaults_only(c):
            continue
        v = value(c)
        if v is None or c.get("threads") is None:
            continue
        out.setdefault(tuple(c.get(k) for k in group_keys), []).append((c["threads"], v, c))
    for points in out.values():
        points.sort(key=lambda p: p[0])
    return out


def fig5_1a(measured, simulated, out, wrote):
    scenes = scenes_of(measured) or scenes_of(simulated)
    scenes += [s for s in scenes_of(simulated) if s is not None and s not in scenes]
    drawn = False
    for scene in scenes:
        mine = [c for c in measured if c.get("scene") == scene]
        sims = [c for c in simulated if c.get("scene", scene) == scene]
        speed = lambda c: num(c, "speedup_vs_sequential") or num(c, "speedup")  # noqa: E731
        meas = {k: v for k, v in curves(mine, speed).items() if len(v) >= 2}
        sim = {k: v for k, v in curves(sims, speed).items() if v}
        if not meas and not sim:
            continue
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        top = max(p[0] for pts in list(meas.values()) + list(sim.values()) for p in pts)
        ax.plot([1, top], [1, top], color="black", linestyle=":", linewidth=1, label="ideal")
        ranged = False
        for i, ((variant, queue), pts) in enumerate(sorted(meas.items(), key=lambda kv: str(kv[0]))):
            naive = queue == "naive"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour(variant),
                    marker="s" if naive else "o", linestyle="-", alpha=0.55 if naive else 1.0,
                    label=f"{variant}, {'naive (first version)' if naive else 'optimized'} queue")
            # The range over runs: the same sequential median against this point's slowest
            # and fastest run (offset sideways so that the bars do not hide each other).
            for t, v, c in pts:
                med, lo, hi = (num(c, "wall_seconds", k) for k in ("median", "max", "min"))
                if med and lo and hi and lo > hi:
                    x = t + 0.02 * (i - len(meas) / 2)
                    ax.errorbar([x], [v], yerr=[[v - v * med / lo], [v * med / hi - v]],
                                color=colour(variant), alpha=0.55 if naive else 1.0,
                                capsize=2, linewidth=0.8)
                    ranged = True
            for t, v, c in pts:
                if c.get("speedup_note"):
                    ax.annotate("*", (t, v), textcoords="offset points", xytext=(4, 4))
        for (variant, queue), pts in sorted(sim.items(), key=lambda kv: str(kv[0])):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour(variant),
                    linestyle="--", marker="x",
                    label=f"{variant}, {queue or 'optimized'} queue (simulated)")
        ax.set_xlabel("threads")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel("speed-up against sequential")
        ax.set_title(f"Fig. 5.1a: speed-up, {scene}" +
                     ("\n(medians; bars: slowest to fastest run against the sequential median)"
                      if ranged else ""), fontsize=10 if ranged else None)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        if any(c.get("speedup_note") for pts in meas.values() for _, _, c in pts):
            fig.text(0.01, -0.02, "* elements differ from sequential by more than 1 %",
                     fontsize=8)
        save(fig, out, "fig5_1a" + suffix(scene, scenes), wrote)
        drawn = True
    if not drawn:
        skip("fig5_1a", "no parallel variant measured at two or more thread counts")


def fig5_1b(measured, simulated, out, wrote):
    scenes = scenes_of(measured)
    drawn = False
    for scene in scenes:
        mine = [c for c in measured if c.get("scene") == scene and c.get("queue") != "naive"]
        groups = {k: v for k, v in curves(mine, lambda c: num(c, "cumulated_seconds", "complete"),
                                           ("variant",)).items() if len(v) >= 2}
        if not groups:
            continue
        fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 4), squeeze=False)
        for ax, ((variant,), pts) in zip(axes[0], sorted(groups.items())):
            t = [p[0] for p in pts]
            cfgs = [p[2] for p in pts]
            for key, style in (("complete", "-o"), ("lock", "-s"), ("corrected", "-^")):
                ax.plot(t, [num(c, "cumulated_seconds", key) for c in cfgs], style, label=key)
            sims = sorted((c for c in simulated if c.get("variant") == variant and
                           num(c, "cumulated_seconds", "complete") is not None),
                          key=lambda c: c.get("threads", 0))
            if sims:
                ax.plot([c["threads"] for c in sims],
                        [num(c, "cumulated_seconds", "complete") for c in sims], "--",
                        color="grey", label="complete (simulated)")
            ax.set_title(variant)
            ax.set_xlabel("threads")
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.set_ylabel("cumulated seconds")
            ax.set_ylim(bottom=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        fig.suptitle(f"Fig. 5.1b: cumulated times (complete = P·T_P, corrected = complete − lock), {scene}")
        save(fig, out, "fig5_1b" + suffix(scene, scenes), wrote)
        drawn = True
    if not drawn:
        skip("fig5_1b", "no parallel variant measured at two or more thread counts")


def short(c):
    parts = [c.get("variant", "?"), f"x{c.get('threads', '?')}"]
    for k, default in (("queue", "optimized"), ("lazy_copy", "on"), ("lures", "on"),
                       ("arena", "thread"), ("scheduler", "paper"), ("pin", "none"),
                       ("batches", "on")):
        if c.get(k, default) != default:
            parts.append(f"{k} {c[k]}")
    return " ".join(parts)


def locks(measured, out, wrote):
    cfgs = [c for c in measured if c.get("variant") != "sequential" and c.get("locks")]
    if not cfgs:
        skip("locks", "no parallel configuration with lock counters")
        return
    classes = sorted({k for c in cfgs for k in c["locks"]})
    scenes = scenes_of(cfgs)
    labels = [short(c) + (f"\n{c['scene']}" if len(scenes) > 1 else "") for c in cfgs]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(max(6, 0.55 * len(cfgs) + 2), 7), sharex=True)
    bottom = [0.0] * len(cfgs)
    for cls in classes:
        vals = [num(c, "locks", cls, "wait_seconds") or 0.0 for c in cfgs]
        ax.bar(range(len(cfgs)), vals, bottom=bottom, label=cls)
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax.set_ylabel("lock wait, seconds (all workers)")
    ax.set_title("Lock wait per lock class")
    ax.legend(fontsize=8)
    idle = [num(c, "idle_task_seconds") or 0.0 for c in cfgs]
    barrier = [num(c, "idle_barrier_seconds") or 0.0 for c in cfgs]
    ax2.bar(range(len(cfgs)), idle, label="idle for tasks")
    ax2.bar(range(len(cfgs)), barrier, bottom=idle, label="final barrier")
    ax2.set_ylabel("idle, seconds (all workers)")
    ax2.legend(fontsize=8)
    ax2.set_xticks(range(len(cfgs)))
    ax2.set_xticklabels(labels, rotation=60, ha="right", fontsize=7)
    save(fig, out, "locks", wrote)


ACCOUNT_ORDER = ["setup", "startup", "phase/transfer", "phase/receivers", "phase/push_pull",
                 "phase/copy", "phase/lure_merge", "phase/scheduling", "lock_wait", "idle_task",
                 "final_barrier", "wrap_up"]


def account(measured, out, wrote):
    """Where the time went: each configuration's threads x wall split into its buckets."""
    cfgs = [c for c in measured if isinstance(c.get("accounting"), dict) and
            num(c, "accounting", "threads_x_wall")]
    if not cfgs:
        skip("account", "no run with a time account (hrad solve's \"accounting\")")
        return
    scenes = scenes_of(cfgs)
    labels = [short(c) + (f"\n{c['scene']}" if len(scenes) > 1 else "") for c in cfgs]
    fig, ax = plt.subplots(figsize=(max(6, 0.55 * len(cfgs) + 3), 5))
    bottom = [0.0] * len(cfgs)
    palette = plt.get_cmap("tab20").colors
    for k, name in enumerate(ACCOUNT_ORDER):
        vals = []
        for c in cfgs:
            a = c["accounting"]
            if name == "lock_wait":
                v = sum(x for k, x in a.items() if k.startswith("lock_wait/") and
                        isinstance(x, (int, float)))
            else:
                v = num(c, "accounting", name) or 0.0
            vals.append(100.0 * v / num(c, "accounting", "threads_x_wall"))
        if not any(vals):
            continue
        ax.bar(range(len(cfgs)), vals, bottom=bottom, label=name.replace("phase/", ""),
               color=palette[(2 * k) % 20 if k < 10 else (2 * k - 19) % 20])
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax.axhline(100, color="black", linewidth=0.8, linestyle=":")
    ax.set_ylabel("% of threads x wall")
    ax.set_title("Where the time went (measured): each bucket's median over runs, so a bar of\n"
                 "several runs need not add up to 100 %; one run's does, within its unaccounted share",
                 fontsize=10)
    ax.set_xticks(range(len(cfgs)))
    ax.set_xticklabels(labels, rotation=60, ha="right", fontsize=7)
    ax.legend(fontsize=7, bbox_to_anchor=(1.01, 1), loc="upper left")
    save(fig, out, "account", wrote)


def schedulers(measured, out, wrote):
    cfgs = [c for c in measured if c.get("variant") != "sequential" and
            defaults_only(c, but=("scheduler",)) and c.get("queue", "optimized") == "optimized"]
    if not cfgs:
        skip("schedulers", "no parallel configuration")
        return
    rows = sorted(cfgs, key=lambda c: (str(c.get("scene")), c.get("scheduler", ""),
                                       c.get("variant"), c.get("threads", 0)))
    labels = [f"{c.get('scheduler', 'paper')}\n{c['variant']} x{c.get('threads')}\n{c.get('scene')}"
              for c in rows]
    x = range(len(rows))
    panels = [
        ("time, s (median)", [num(c, "wall_seconds", "median") for c in rows], None),
        ("shots", [num(c, "shots") for c in rows], None),
        ("lock wait and idle, s", [num(c, "cumulated_seconds", "lock") for c in rows],
         [num(c, "idle_task_seconds") for c in rows]),
        ("answer deviation from sequential, %",
         [100 * (num(c, "answer_deviation", "power_weighted_mean") or 0) for c in rows],
         [100 * (num(c, "answer_deviation", "worst_at_1_percent_power") or 0) for c in rows]),
    ]
    fig, axes = plt.subplots(1, 4, figsize=(max(12, 1.2 * len(rows) * 2), 4.5))
    for ax, (title, first, second) in zip(axes, panels):
        first = [v or 0 for v in first]
        if second is None:
            ax.bar(x, first)
        else:
            w = 0.4
            names = ("lock", "idle for tasks") if "lock" in title else \
                ("power-weighted mean", "worst, surfaces >= 1 % power")
            ax.bar([i - w / 2 for i in x], first, w, label=names[0])
            ax.bar([i + w / 2 for i in x], [v or 0 for v in second], w, label=names[1])
            ax.legend(fontsize=7)
        ax.set_title(title, fontsize=10)
        ax.set_xticks(list(x))
        ax.set_xticklabels(labels, fontsize=6)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle("Schedulers compared")
    fig.tight_layout()
    save(fig, out, "schedulers", wrote)


def arena(measured, out, wrote):
    cfgs = [c for c in measured if c.get("variant") != "sequential" and
            num(c, "memory", "utilisation") is not None]
    if not cfgs:
        skip("arena", "no run reported element memory in use and reserved")
        return
    groups = {}
    for c in cfgs:
        groups.setdefault((c.get("arena", "thread"), c.get("threads", 1)), []).append(
            num(c, "memory", "utilisation"))
    keys = sorted(groups, key=lambda k: (k[0], k[1]))
    fig, ax = plt.subplots(figsize=(max(5, 0.6 * len(keys) + 2), 4))
    vals = [100 * sum(groups[k]) / len(groups[k]) for k in keys]
    ax.bar(range(len(keys)), vals, color=["tab:purple" if k[0] == "thread" else "tab:orange"
                                          for k in keys])
    ax.set_xticks(range(len(keys)))
    ax.set_xticklabels([f"{a}\nx{t}" for a, t in keys], fontsize=8)
    ax.set_ylabel("element bytes in use / reserved, %")
    ax.set_ylim(0, 100)
    ax.set_title("Arena memory utilisation (mean over variants)")
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, out, "arena", wrote)


def cache(measured, out, wrote):
    rows = []
    for c in measured:
        k = c.get("cache") or {}
        if k.get("available") is False:
            continue
        l1 = k.get("l1_hit_rate", k.get("d1_hit_rate"))
        l2 = k.get("l2_hit_rate", k.get("ll_hit_rate"))
        if l1 is not None:
            rows.append((c, l1, l2, bool(k.get("simulated"))))
    if not rows:
        skip("cache", "no measured (PAPI) or simulated (cachegrind) cache-hit rates")
        return
    fig, ax = plt.subplots(figsize=(max(5, 0.9 * len(rows) + 2), 4))
    w = 0.4
    for i, (c, l1, l2, sim) in enumerate(rows):
        hatch = "//" if sim else None
        ax.bar(i - w / 2, 100 * l1, w, color="tab:blue", hatch=hatch,
               label="L1 data" if i == 0 else None)
        if l2 is not None:
            ax.bar(i + w / 2, 100 * l2, w, color="tab:orange", hatch=hatch,
                   label="L2 / last level (of L1 misses)" if i == 0 else None)
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels([short(c) + ("\n(simulated)" if sim else "") + f"\n{c.get('scene')}"
                        for c, _, _, sim in rows], fontsize=7)
    ax.set_ylabel("hit rate, %")
    ax.set_ylim(0, 100)
    any_sim = any(r[3] for r in rows)
    ax.set_title("Data-cache hit rates" +
                 (" (hatched: simulated by cachegrind)" if any_sim else " (PAPI)"))
    ax.legend(fontsize=8, loc="lower right")
    save(fig, out, "cache", wrote)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="sweep directory (holds summary.json)")
    parser.add_argument("--out", help="where the figures go (default: DIR/figures)")
    args = parser.parse_args()
    _, measured, simulated = load(args.dir)
    out = args.out or os.path.join(args.dir, "figures")
    os.makedirs(out, exist_ok=True)
    wrote = []
    fig5_1a(measured, simulated, out, wrote)
    fig5_1b(measured, simulated, out, wrote)
    locks(measured, out, wrote)
    account(measured, out, wrote)
    schedulers(measured, out, wrote)
    arena(measured, out, wrote)
    cache(measured, out, wrote)
    print(f"figures: wrote {', '.join(wrote) or 'nothing'} (PNG and SVG) in {out}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
