#!/usr/bin/env bash
# GPU check for the OpenCL engine (not run in CI): build, run the `opencl` tests on the GPU's
# OpenCL platform, then a benchmark sweep. Results go to $RESULTS (default $OUT if set, else
# ./results-gpu): env.txt, clinfo.txt, build.log, ctest.txt, bench.jsonl (one JSON per run),
# bench/*.err, summary.txt.
#
#   .ci/gpu-run.sh                 # full sweep (about 5-8 minutes on one H100)
#   QUICK=1 .ci/gpu-run.sh         # tests + a few benchmark points (about 2 minutes)
#   IBD_OPENCL_DEVICE=NVIDIA .ci/gpu-run.sh   # device by name substring or "P:D"
#   QUICK=1 N=50 STEPS=2 BUILD=build-opencl .ci/gpu-run.sh   # smoke test on a CPU with pocl
set -u
cd "$(dirname "$0")/.."
RESULTS=${RESULTS:-${OUT:-$PWD/results-gpu}}
BUILD=${BUILD:-build-opencl-gpu}
JOBS=${JOBS:-$(nproc)}
PER_RUN_TIMEOUT=${PER_RUN_TIMEOUT:-120}
mkdir -p "$RESULTS/bench"
export IBD_OPENCL_DEVICE=${IBD_OPENCL_DEVICE:-}

{
  date -u; uname -a; nproc; free -g
  nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>&1 || true
} > "$RESULTS/env.txt" 2>&1
(clinfo -l; clinfo) > "$RESULTS/clinfo.txt" 2>&1 || echo "clinfo missing" >> "$RESULTS/clinfo.txt"

cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DIBD_WITH_OPENCL=ON -DIBD_WITH_LIGGGHTS=OFF \
      -DIBD_WITH_VTK=OFF > "$RESULTS/build.log" 2>&1 &&
  cmake --build "$BUILD" -j"$JOBS" --target ibd-bench test_pool test_opencl_engine \
      >> "$RESULTS/build.log" 2>&1
if [ $? -ne 0 ]; then echo "BUILD FAILED (see build.log)" | tee "$RESULTS/summary.txt"; exit 1; fi

(cd "$BUILD" && timeout 600 ctest -L opencl --output-on-failure && timeout 120 ctest -R "^Pool\." --output-on-failure) > "$RESULTS/ctest.txt" 2>&1
echo "ctest exit $?" >> "$RESULTS/ctest.txt"

BENCH="$BUILD/src_fix_ibd/ibd-bench"
run() {  # run NAME ARGS...: one JSON line into bench.jsonl
  local name=$1; shift
  echo "== $name: $*" >&2
  if timeout "$PER_RUN_TIMEOUT" "$BENCH" "$@" > "$RESULTS/bench/$name.json" 2> "$RESULTS/bench/$name.err"; then
    cat "$RESULTS/bench/$name.json" >> "$RESULTS/bench.jsonl"
  else
    echo "{\"name\": \"$name\", \"failed\": true, \"args\": \"$*\"}" >> "$RESULTS/bench.jsonl"
  fi
}
: > "$RESULTS/bench.jsonl"
T=$(nproc)
N=${N:-2000}
STEPS=${STEPS:-20}
if [ -n "${QUICK:-}" ]; then
  C="--particles $N --grid 32 --steps $STEPS --precision float --threads $T"
  run cpu_f32 $C --backend cpu
  run res_f32 $C --backend opencl --mode resident
  run swp_f32 $C --backend opencl --mode swapped --packet 250 --queues 3
else
  for prec in float double; do
    C="--particles $N --grid 32 --steps $STEPS --precision $prec --threads $T"
    run cpu_${prec} $C --backend cpu
    for L in 64 128 256; do
      run res_${prec}_L$L $C --backend opencl --mode resident --local $L
    done
    for P in 125 250 500; do
      for Q in 2 3; do
        run swp_${prec}_P${P}_Q${Q} $C --backend opencl --mode swapped --packet $P --queues $Q
      done
    done
    run swp_${prec}_K5 $C --backend opencl --mode swapped --packet 250 --queues 3 --residency 5
    bytes=4; [ "$prec" = double ] && bytes=8
    run swp_${prec}_budget10 $C --backend opencl --swap-memory $((N*32768*bytes/10)) --queues 2
  done
  for G in 16 24 48; do
    run res_float_G$G --particles $N --grid $G --steps $STEPS --precision float --threads $T \
        --backend opencl --mode resident
  done
  run res_float_N4x --particles $((4*N)) --grid 32 --steps $STEPS --precision float --threads $T \
      --backend opencl --mode resident
  run swp_float_N4x --particles $((4*N)) --grid 32 --steps $STEPS --precision float --threads $T \
      --backend opencl --mode swapped --packet 500 --queues 3
fi

PY=$(command -v python3 || echo /usr/bin/python3)
"$PY" - "$RESULTS/bench.jsonl" > "$RESULTS/summary.txt" <<'PYEOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print("%-9s %-8s %-6s %5s %4s %6s %3s %5s %12s %10s %8s %8s" % ("backend", "mode", "prec",
      "grid", "L", "packet", "Q", "N", "updates/s", "ns/p-step", "copyGB/s", "roofline"))
for r in rows:
    if r.get("failed"):
        print("FAILED", r["name"], r["args"]); continue
    print("%-9s %-8s %-6s %5d %4s %6s %3s %5d %12.4g %10.4g %8.1f %8.3f" % (
        r["backend"], r.get("mode", "-"), r["precision"], r["grid"], r.get("local_size", "-"),
        r.get("packet", "-"), r.get("queues", "-"), r["particles"], r["node_updates_per_s"],
        r["ns_per_particle_step"], r["copy_GBps"], r["roofline_fraction"]))
PYEOF
grep -E "tests passed|tests failed|ctest exit" "$RESULTS/ctest.txt" >> "$RESULTS/summary.txt"
cat "$RESULTS/summary.txt"
