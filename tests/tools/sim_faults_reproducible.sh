#!/usr/bin/env bash
# uavinspect-sim --faults (the in-memory bus's seeded fault model), what docs/reliability.md claims:
#  - 20 % drop plus 100 ms +- 50 ms delay (5 + U{0..10} steps at dt = 0.01 s), run twice with the
#    same seed: every result file byte-identical (summary.json without its wall-clock keys),
#    100 % of the reachable targets, 0 violations of any kind;
#  - agents {0, 1} partitioned from the others for 20 s (steps 100..2100), then healed: 100 %,
#    0 violations (separation included).
# usage: sim_faults_reproducible.sh UAVINSPECT_SIM WORKDIR
set -euo pipefail
sim=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cat > "$work/small.yaml" <<'YAML'
object: {scale: 0.5, center_in_region: true}
control: {law: complete}
simulation: {time_limit: 400}
YAML
fail=0
check() {  # $1 = results dir, $2 = what
  python3 - "$1/summary.json" "$2" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
what = sys.argv[2]
bad = {k: v for k, v in s["violations"].items() if isinstance(v, int) and v}
ok = s["reachable_completeness_percent"] == 100.0 and not bad and not s["diverged"]
print("%s: reachable %.1f %%, mission %.2f s, violations %s, min separation %.2f m -> %s" % (
    what, s["reachable_completeness_percent"], s["mission_time_s"] or -1, bad or 0,
    s["min_uav_separation_m"], "ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
}
for run in a b; do
  "$sim" "$work/small.yaml" -o "$work/loss-$run" --faults drop=0.2,delay=5,jitter=10,seed=3 \
    > "$work/loss-$run.log" 2>&1
done
check "$work/loss-a" "drop 20 % + delay 100 +- 50 ms"
for f in timeseries.csv targets.csv facets.csv cells_t0.json; do
  cmp "$work/loss-a/$f" "$work/loss-b/$f" || { echo "loss: $f differs between two runs of seed 3"; fail=1; }
done
# summary.json without its top-level wall-clock keys (wall_time_s, wall_setup: times and memory
# of this machine), as /work/notes/byteid.sh compares it.
python3 - "$work/loss-a/summary.json" "$work/loss-b/summary.json" <<'PY' ||
import json, sys
a, b = ({k: v for k, v in json.load(open(p)).items() if not k.startswith("wall")} for p in sys.argv[1:])
sys.exit(0 if a == b else 1)
PY
  { echo "loss: summary.json differs between two runs of seed 3"; fail=1; }
"$sim" "$work/small.yaml" -o "$work/partition" --faults partition=100:2100:0+1 \
  > "$work/partition.log" 2>&1
check "$work/partition" "partition {0,1} | {2,3,4} for 20 s"
[ $fail = 0 ] && echo "same seed: byte-identical; both runs complete without a violation"
exit $fail
