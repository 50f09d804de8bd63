#!/usr/bin/env bash
# `hrad sweep --slurm` against a real one-node Slurm started here (local_cluster.sh): a small
# sweep submitted as job arrays, waited for, merged, and its summary checked against a local
# run of the same sweep on the work counters; then a task cancelled mid-run (scancel of one
# array element) shows as failed with Slurm's state and its log, and a re-submission runs
# only it. Usage: slurm_sweep_test.sh HRAD. Needs root (or sudo), slurm-wlm and munge
# (scripts/setup).
set -euo pipefail
hrad=$(readlink -f "$1")
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ "$(id -u)" -ne 0 ]; then  # slurmd starts the jobs: root, or sudo without a password
  if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then exec sudo -n -E bash "$0" "$@"; fi
  fail "needs root (or sudo without a password): slurmd starts the jobs"
fi
for c in munged slurmctld slurmd sbatch squeue scancel; do
  command -v "$c" >/dev/null || fail "$c is not installed: scripts/setup installs slurm-wlm and munge"
done

source "$here/local_cluster.sh"
work=$(mktemp -d /tmp/hrad-slurm-test.XXXXXX)
trap 'cluster_stop; rm -rf "$work"' EXIT
cluster_start "$work/cluster" || { tail -20 "$work"/cluster/log/*.log >&2; fail "cluster did not start"; }
cd "$work"

# Waits until no run of the sweep is pending or running (at most $3 s); prints the status.
wait_sweep() {
  local config=$1 out=$2 limit=$3 i status
  for i in $(seq 1 $((limit * 5))); do
    status=$("$hrad" sweep "$config" --out "$out" --status)
    if ! grep -qE '^(running|pending) ' <<<"$status"; then
      echo "$status"
      return 0
    fi
    sleep 0.2
  done
  echo "$status" >&2
  fail "$out: still running after $limit s"
}

# --- 1. A small sweep as arrays, against the same sweep run locally ---
cat > small.json <<'EOF'
{
  "description": "Slurm test: the Cornell box, sequential and transfer on 1 and 2 threads",
  "scenes": ["cornell"],
  "solve": {"order": 1, "epsilon": 1e-2, "convergence": 0.9},
  "variants": ["sequential", "transfer"],
  "threads": [1, 2],
  "repetitions": 2,
  "time_limit_seconds": 120
}
EOF
jobs=$("$hrad" sweep small.json --out cluster-sweep --slurm --time 5 -q)
[ "$(wc -l <<<"$jobs")" -eq 2 ] || fail "expected two arrays (1 and 2 threads), got: $jobs"
grep -q -- '--cpus-per-task=2' cluster-sweep/slurm/submit-2.sh || fail "2-thread array without --cpus-per-task=2"
grep -q -- '--array=0-3' cluster-sweep/slurm/submit-1.sh || fail "1-thread array is not 4 tasks"
status=$(wait_sweep small.json cluster-sweep 120)
grep -q '6 runs: 6 done' <<<"$status" || { echo "$status" >&2; fail "not every run done"; }
"$hrad" sweep small.json --out cluster-sweep --merge
"$hrad" sweep small.json --out local-sweep -q
/usr/bin/python3 - cluster-sweep local-sweep <<'EOF'
import json, sys, glob, re
cluster, local = (json.load(open(f"{d}/summary.json")) for d in sys.argv[1:3])
def by_id(s):
    return {c["id"]: c for c in s["configurations"]}
c, l = by_id(cluster), by_id(local)
assert c.keys() == l.keys(), (c.keys(), l.keys())
for key in c:
    a, b = c[key], l[key]
    assert a["runs"]["ok"] == b["runs"]["ok"] == 2, (key, a["runs"], b["runs"])
    # Sequential and 1-thread solves are deterministic: every counter equal. 2-thread ones
    # are not (the shooting order): the mesh within 1 %, as the regression check allows.
    exact = a["threads"] == 1
    for counter in ("elements", "leaves", "shots", "rays") if exact else ("elements", "leaves"):
        x, y = a[counter], b[counter]
        ok = x == y if exact else abs(x - y) <= 0.01 * max(abs(y), 1)
        assert ok, f"{key}: {counter} {x} on the cluster, {y} locally"
for f in glob.glob(f"{sys.argv[1]}/runs/*.json"):
    run = json.load(open(f))
    slurm = run["sweep"]["slurm"]
    assert slurm["node"] == "hradnode", f
    threads = int(re.search(r"\.t(\d+)\.", run["sweep"]["setting"]).group(1))
    assert slurm["cpus_per_task"] == threads, (f, slurm)
    assert run["topology"]["pus"] > 0 and run["sweep"]["machine"], f
print("slurm test: the cluster's summary matches the local sweep's on every work counter")
EOF

# --- 2. A task cancelled mid-run fails visibly, and a re-submission runs only it ---
cat > kill.json <<'EOF'
{
  "description": "Slurm test: a short run and a longer one, cancelled while it runs",
  "matrix": [
    {"scenes": ["cornell"], "solve": {"order": 1, "epsilon": 1e-2, "convergence": 0.9}},
    {"scenes": ["office-floor:rooms=2"], "solve": {"order": 1, "convergence": 0.999}}
  ],
  "variants": ["sequential"],
  "threads": [1],
  "time_limit_seconds": 300
}
EOF
job=$("$hrad" sweep kill.json --out kill-sweep --slurm --time 10 -q)
long=$(/usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["runs"]; print([i for i,x in enumerate(r) if x.startswith("office")][0], [x for x in r if x.startswith("office")][0])' kill-sweep/slurm/submit-1.json)
task=${long%% *}
long_id=${long#* }
for i in $(seq 1 300); do  # until the long run's task has started it
  grep -qs '"state": "running"' "kill-sweep/slurm/attempts/$long_id.json" && break
  sleep 0.1
done
grep -qs '"state": "running"' "kill-sweep/slurm/attempts/$long_id.json" || fail "the long run never started"
scancel "${job}_${task}"
status=$(wait_sweep kill.json kill-sweep 60)
echo "$status"
grep -q "^failed-in-slurm  $long_id \[${job}_${task}\]: Slurm: CANCELLED" <<<"$status" ||
  fail "the cancelled task does not show as failed with Slurm's state"
grep -q "    | .*cancelled" <<<"$status" || fail "no log tail for the cancelled task"
grep -q '1 done' <<<"$status" || fail "the short run is not done"
[ ! -e "kill-sweep/runs/$long_id.json" ] || fail "a cancelled run was recorded"
"$hrad" sweep kill.json --out kill-sweep --slurm --time 10 -q >/dev/null
/usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))["runs"]
assert r == [sys.argv[2]], f"re-submitted {r}, expected only {sys.argv[2]}"' kill-sweep/slurm/submit-2.json "$long_id"
status=$(wait_sweep kill.json kill-sweep 120)
grep -q '2 runs: 2 done' <<<"$status" || { echo "$status" >&2; fail "the re-submitted run did not finish"; }
echo "slurm test: cancelled ${job}_${task} showed as failed (CANCELLED, log tail); the re-submission ran only it; 2 of 2 done"
