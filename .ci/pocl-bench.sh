#!/usr/bin/env bash
# The docs/opencl.md measurement on a CPU with pocl: CPU engine vs OpenCL resident vs swapped,
# float, 2000 particles at 32^3, repeated REPS times in interleaved order (a shared machine is
# noisy; the summary reports the best and the median of each). Writes $RESULTS/bench.jsonl and
# prints a summary. Not run in CI.
#   BUILD=build-opencl STEPS=10 REPS=3 .ci/pocl-bench.sh
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-opencl}
RESULTS=${RESULTS:-$BUILD/bench-pocl}
STEPS=${STEPS:-10}
REPS=${REPS:-3}
T=${THREADS:-$(nproc)}
B="$BUILD/src_fix_ibd/ibd-bench"
C="--particles ${PARTICLES:-2000} --grid ${GRID:-32} --steps $STEPS --precision float --threads $T --copy-mib 128"
mkdir -p "$RESULTS"
: > "$RESULTS/bench.jsonl"
for rep in $(seq "$REPS"); do
  for cfg in "cpu|--backend cpu" \
             "resident|--backend opencl --mode resident" \
             "swapped_P100_Q2|--backend opencl --mode swapped --packet 100 --queues 2" \
             "swapped_P100_Q3|--backend opencl --mode swapped --packet 100 --queues 3" \
             "swapped_budget10pct_Q2|--backend opencl --swap-memory $((2000*32768*4/10)) --queues 2"; do
    name=${cfg%%|*}; args=${cfg#*|}
    echo "== rep $rep $name" >&2
    $B $C $args 2>> "$RESULTS/stderr.txt" | sed "s/^{/{\"name\": \"$name\", /" >> "$RESULTS/bench.jsonl"
  done
done
/usr/bin/python3 - "$RESULTS/bench.jsonl" <<'PYEOF'
import json, sys, statistics
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
by = {}
for r in rows: by.setdefault(r["name"], []).append(r)
best = {k: max(x["node_updates_per_s"] for x in v) for k, v in by.items()}
med = {k: statistics.median(x["node_updates_per_s"] for x in v) for k, v in by.items()}
print("%-24s %6s %14s %14s %10s %10s %14s %12s" % ("config", "runs", "best upd/s", "median upd/s",
      "best/res", "best/cpu", "host<->dev B", "peak RSS B"))
for k, v in by.items():
    print("%-24s %6d %14.4g %14.4g %10.3f %10.3f %14.4g %12.4g" % (k, len(v), best[k], med[k],
          best[k] / best["resident"], best[k] / best["cpu"], v[0]["bytes_moved_host_device"],
          max(x["peak_rss_bytes"] for x in v)))
print("copy_GBps best %.1f; roofline_fraction (best cpu, best resident): %.4f %.4f" % (
      max(r["copy_GBps"] for r in rows),
      max(r["roofline_fraction"] for r in by["cpu"]), max(r["roofline_fraction"] for r in by["resident"])))
PYEOF
