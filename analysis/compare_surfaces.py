#!/usr/bin/env python3
"""Per-surface comparison of two hrad result JSONs of the same scene.

    compare_surfaces.py REFERENCE.json OTHER.json [--tolerance 0.01] [--worst 10]

For every surface and channel with radiosity in the reference, the relative deviation
|B_other - B_ref| / B_ref. Prints how many exceed the tolerance, the worst deviation among
surfaces by their share of the scene's power (area x radiosity), the power-weighted mean
deviation, and the worst surfaces. Channels black in the reference have no relative
deviation; they count in the weighted mean only. Standard library only.
"""
import argparse
import json
import sys

BANDS = [(0.01, ">= 1 %"), (0.001, ">= 0.1 %"), (0.0, "all")]


def load(path):
    try:
        with open(path) as f:
            result = json.load(f)
        surfaces = {s["name"]: s for s in result["surfaces"]}
        if "name" not in result["scene"] or "convergence" not in result["stats"]:
            raise KeyError("scene.name or stats.convergence")
        return surfaces, result
    except (OSError, ValueError, KeyError, TypeError) as err:
        sys.exit(f"compare_surfaces: {path}: not an hrad result with surfaces ({err})")


def compare(ref, other, tolerance):
    """The deviations of `other` from `ref` (name -> surface dicts): a summary dict and the
    rows (deviation, power share, name, channel), worst first."""
    rows = []
    weighted = [0.0, 0.0, 0.0]
    total = [0.0, 0.0, 0.0]
    for s in ref.values():
        for c in range(3):
            total[c] += s["area"] * s["radiosity"][c]
    for name, s in ref.items():
        for c in range(3):
            want = s["radiosity"][c]
            have = other[name]["radiosity"][c]
            weighted[c] += s["area"] * abs(have - want)
            if want > 0:
                rows.append((abs(have - want) / want, s["area"] * want / total[c], name, c))
    rows.sort(reverse=True)
    summary = {
        "channels": len(rows),
        "tolerance": tolerance,
        "beyond_tolerance": sum(1 for r in rows if r[0] > tolerance),
        "worst_by_power_share": {
            label: max((r[0] for r in rows if r[1] >= floor), default=0.0)
            for floor, label in BANDS
        },
        "power_weighted_mean": max(
            (w / t for w, t in zip(weighted, total) if t > 0), default=0.0),
        "worst": [{"surface": name, "channel": "RGB"[c], "deviation": dev, "power_share": share}
                  for dev, share, name, c in rows[:10]],
    }
    return summary, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reference")
    parser.add_argument("other")
    parser.add_argument("--tolerance", type=float, default=0.01)
    parser.add_argument("--worst", type=int, default=10)
    parser.add_argument("--json", help="also write the summary here")
    args = parser.parse_args()
    ref, ref_result = load(args.reference)
    other, other_result = load(args.other)
    if ref_result["scene"]["name"] != other_result["scene"]["name"]:
        sys.exit("compare_surfaces: the results are of different scenes: "
                 f"{ref_result['scene']['name']} and {other_result['scene']['name']}")
    if set(ref) != set(other):
        sys.exit("compare_surfaces: the results have different surfaces")
    summary, rows = compare(ref, other, args.tolerance)

    def describe(result):
        cfg = result.get("config", {})
        return (f"{cfg.get('variant', '?')} x{cfg.get('threads', '?')}, epsilon "
                f"{cfg.get('epsilon', '?')}, convergence {result['stats']['convergence']:.6f}"
                f", order seed {cfg.get('order_seed', 0)}")

    print(f"reference: {args.reference}: {describe(ref_result)}")
    print(f"other:     {args.other}: {describe(other_result)}")
    print(f"{summary['channels']} surface channels, {summary['beyond_tolerance']} beyond "
          f"{100 * args.tolerance:g} %")
    for floor, label in BANDS:
        band = sum(1 for r in rows if r[1] >= floor)
        worst = summary["worst_by_power_share"][label]
        print(f"  power share {label:>9}: {band:5d} channels, worst {100 * worst:7.3f} %")
    print("power-weighted mean deviation (worst channel): "
          f"{100 * summary['power_weighted_mean']:.4f} %")
    for dev, share, name, c in rows[: args.worst]:
        print(f"  {100 * dev:8.3f} %  share {100 * share:8.5f} %  {name} [{'RGB'[c]}]")
    if args.json:
        summary["reference"] = {"file": args.reference, "config": ref_result.get("config")}
        summary["other"] = {"file": args.other, "config": other_result.get("config")}
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
