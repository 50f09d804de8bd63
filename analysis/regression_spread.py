#!/usr/bin/python3
"""The spread of each regression signal over repeated runs of the check on unchanged code:
what the thresholds in bench/regression/cases.json rest on.

    /usr/bin/python3 analysis/regression_spread.py RUN.json... [--json OUT]

Each RUN.json is a `hrad regress` measurement (DIR/regression.json). For every case and
signal it prints the spread (max - min) / median over the runs; then, per signal, the
largest spread over the cases. Counters are reported as the number of cases whose
counters were not identical in every run (0 expected).
"""
import argparse
import json
import statistics
import sys

SIGNALS = [
    ("instructions", lambda c: c.get("instructions", {}).get("instructions")),
    ("d1_misses", lambda c: c.get("instructions", {}).get("d1_misses")),
    ("ll_data_misses", lambda c: c.get("instructions", {}).get("ll_data_misses")),
    ("normalized_time", lambda c: c.get("normalized_time")),
    ("speedup", lambda c: c.get("speedup")),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    runs = [json.load(open(p)) for p in a.runs]
    names = list(runs[0]["cases"])
    table, worst = {}, {}
    counters_moved = []
    for n in names:
        cs = [r["cases"].get(n, {}) for r in runs]
        if any("error" in c for c in cs):
            print(f"{n}: failed in some run", file=sys.stderr)
            continue
        if cs[0].get("kind") == "sequential" and any(c.get("counters") != cs[0].get("counters") for c in cs):
            counters_moved.append(n)
        table[n] = {}
        for key, get in SIGNALS:
            vs = [get(c) for c in cs]
            if any(v is None for v in vs):
                continue
            med = statistics.median(vs)
            spread = (max(vs) - min(vs)) / med if med else 0.0
            table[n][key] = {"median": med, "min": min(vs), "max": max(vs), "spread": spread}
            if key not in worst or spread > worst[key][0]:
                worst[key] = (spread, n)
    cal = [r["calibration"]["median"] for r in runs]
    print(f"{len(runs)} runs; calibration kernel median {statistics.median(cal):.4f} s, "
          f"spread {(max(cal) - min(cal)) / statistics.median(cal) * 100:.1f} %")
    for n, sig in table.items():
        print(n + ": " + ", ".join(f"{k} {v['spread'] * 100:.3g} %" for k, v in sig.items()))
    print("worst spread per signal: " + "; ".join(f"{k} {s * 100:.3g} % ({n})" for k, (s, n) in worst.items()))
    print(f"sequential cases whose counters moved between runs: {len(counters_moved)} {counters_moved}")
    if a.json:
        json.dump({"runs": len(runs), "cases": table, "counters_moved": counters_moved,
                   "worst": {k: {"spread": s, "case": n} for k, (s, n) in worst.items()},
                   "calibration": cal}, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
