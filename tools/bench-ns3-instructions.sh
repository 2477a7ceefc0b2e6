# Sourced by tools/bench-ns3.sh --instructions (which checks the build and
# sets $bsn and $ns3): the star preset beside ns-3's lr-wpan in executed
# instructions (callgrind), which, unlike wall time, a loaded shared machine
# does not move. Each side is counted over the same span its wall time
# covers: ours inside sim::RunStar (building the network, the run, the
# summary), ns-3's inside main (building the nodes, Run, Destroy; its static
# initialisers run before main and are not counted, as our process start
# is not). The whole process is shown too. Needs valgrind.
if ! command -v valgrind >/dev/null 2>&1; then
  echo "bench-ns3-instructions: needs valgrind (apt-get install valgrind)" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Instructions of one command: "SPAN WHOLE" (callgrind's totals with and
# without --toggle-collect=$1).
count() {
  span=$1
  shift
  valgrind --tool=callgrind --callgrind-out-file="$work/span.out" --toggle-collect="$span" "$@" >"$work/stdout" 2>"$work/span.log"
  valgrind --tool=callgrind --callgrind-out-file="$work/whole.out" "$@" >/dev/null 2>"$work/whole.log"
  printf '%s %s\n' "$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/span.log")" \
    "$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/whole.log")"
}

echo "| nodes | rate Hz | sim s | our delivery | ns-3 delivery | ours, RunStar | ns-3, main | ratio | ours, process | ns-3, process | ratio, process |"
echo "|------:|--------:|------:|-------------:|--------------:|--------------:|-----------:|------:|--------------:|--------------:|---------------:|"
for rate in 10 100; do
  if [ "$rate" = 10 ]; then duration=${DURATION_10:-10}; else duration=${DURATION_100:-2}; fi
  for nodes in 1 8 24; do
    ours=$(count 'bsn::sim::RunStar*' "$bsn" sim star --json --seed 1 --set nodes=$nodes --set rate=$rate \
      --set payload=20 --set distance=5 --set duration=$duration --set security=none $same_span)
    ours_delivery=$(/usr/bin/python3 -c 'import json,sys; print("%.4f" % json.load(sys.stdin)["network"]["delivery_ratio"])' <"$work/stdout")
    theirs=$(count 'main' "$ns3" $nodes $rate 20 5 $duration 1)
    their_delivery=$(/usr/bin/python3 -c 'import json,sys; print("%.4f" % json.load(sys.stdin)["delivery_ratio"])' <"$work/stdout")
    set -- $ours $theirs
    /usr/bin/python3 -c '
import sys
nodes, rate, duration, od, td, os_, ow, ts, tw = sys.argv[1:]
os_, ow, ts, tw = map(int, (os_, ow, ts, tw))
print("| %5s | %7s | %5s | %12s | %13s | %11.1f M | %8.1f M | %5.1f | %11.1f M | %11.1f M | %14.1f |" % (
    nodes, rate, duration, od, td, os_ / 1e6, ts / 1e6, ts / os_, ow / 1e6, tw / 1e6, tw / ow))
' "$nodes" "$rate" "$duration" "$ours_delivery" "$their_delivery" "$1" "$2" "$3" "$4"
  done
done
