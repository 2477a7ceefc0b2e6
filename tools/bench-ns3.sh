#!/bin/sh
# The star preset beside ns-3's lr-wpan on the same scenario, in one run:
# delivery of both and speed as simulated node-seconds per wall second.
# Needs Debian's libns3-dev (optional; not in setup.sh) and a build with
# bench_ns3_star (bench/ns3, configured where ns-3 is found) and bsn.
# Usage: tools/bench-ns3.sh [--instructions] [BUILD_DIR] (default build/release)
# Wall times: ours is RunStar (setup, run, summary); ns-3's is setup, Run and
# Destroy, and its Run alone is shown too; each the best of REPEATS runs
# (default 3). --instructions: executed instructions instead (callgrind,
# needs valgrind), which machine load does not move: see
# tools/bench-ns3-instructions.sh.
# Points: 1, 8, 24 nodes at 10 and 100 Hz, 20-octet payload, 5 m, seed 1;
# duration 10 s at 10 Hz, 2 s at 100 Hz (DURATION_10, DURATION_100 override).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
mode=wall
if [ "${1:-}" = "--instructions" ]; then
  mode=instructions
  shift
fi
build=${1:-$root/build/release}
bsn=$build/tools/bsn
ns3=$build/bench/ns3/bench_ns3_star
for tool in "$bsn" "$ns3"; do
  if [ ! -x "$tool" ]; then
    echo "bench-ns3: $tool not built (apt-get install libns3-dev, re-run cmake, ninja bsn bench_ns3_star)" >&2
    exit 2
  fi
done
# Both simulate the same span: ns3_star.cpp stops 0.1 s after the duration,
# so ours drains 0.1 s too (its default is 0.5 s; the star's `drain` key).
same_span="--set drain=0.1"
if [ "$mode" = instructions ]; then
  . "$root/tools/bench-ns3-instructions.sh"
  exit 0
fi
security=""
if "$bsn" sim star --seconds 0.01 --set security=none --json >/dev/null 2>&1; then
  security="--set security=none"
fi
payload=20
distance=5
seed=1
export BSN_NS3_ROWS=""
rows=""
for rate in 10 100; do
  if [ "$rate" = 10 ]; then duration=${DURATION_10:-10}; else duration=${DURATION_100:-2}; fi
  for nodes in 1 8 24; do
    # Best of REPEATS (default 3) runs of each, interleaved so both see the
    # same machine load; the runs are deterministic, only the wall differs.
    ours_all=""
    theirs_all=""
    for repeat in $(seq "${REPEATS:-3}"); do
      ours=$("$bsn" sim star --json --seed $seed --set nodes=$nodes --set rate=$rate --set payload=$payload \
        --set distance=$distance --set duration=$duration $security $same_span)
      theirs=$("$ns3" $nodes $rate $payload $distance $duration $seed)
      ours_all="$ours_all$(printf '%s' "$ours" | tr -d '\n')~"
      theirs_all="$theirs_all$(printf '%s' "$theirs" | tr -d '\n')~"
    done
    rows="$rows$nodes $rate $duration|$ours_all|$theirs_all
"
  done
done
printf '%s' "$rows" | /usr/bin/python3 -c '
import json, sys
print("| nodes | rate Hz | sim s | our delivery | ns-3 delivery | our wall s | ns-3 wall s | speed ratio (ours / ns-3) | ns-3 Run s | ratio to Run only |")
print("|------:|--------:|------:|-------------:|--------------:|-----------:|------------:|--------------------------:|-----------:|------------------:|")
for line in sys.stdin:
    head, ours, theirs = line.rstrip("\n").split("|")
    nodes, rate, duration = head.split()
    runs = [json.loads(r)["network"] for r in ours.split("~") if r]
    o = min(runs, key=lambda r: r["wall_seconds"])
    runs = [json.loads(r) for r in theirs.split("~") if r]
    t = dict(min(runs, key=lambda r: r["wall_seconds"]))
    t["run_seconds"] = min(r["run_seconds"] for r in runs)
    n = int(nodes); d = float(duration)
    our_speed = n * d / o["wall_seconds"]; their_speed = n * d / t["wall_seconds"]
    their_run_speed = n * d / t["run_seconds"]
    print("| %5s | %7s | %5s | %12.4f | %13.4f | %10.4f | %11.4f | %25.1f | %10.4f | %17.1f |" % (
        nodes, rate, duration, o["delivery_ratio"], t["delivery_ratio"], o["wall_seconds"],
        t["wall_seconds"], our_speed / their_speed, t["run_seconds"], our_speed / their_run_speed))
'
