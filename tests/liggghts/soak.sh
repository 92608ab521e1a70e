#!/bin/bash
# Soak run (not in CI): the discharge deck (liggghts_inputs/in.discharge: batches poured in
# every 2500 steps, the floor opened after 10^4 steps so that particles keep leaving through
# the bottom) for 10^5 DEM steps under mpirun -np 4. Every 10^4 steps it logs the energy
# ledger (f_heat[6], the relative imbalance) and the peak resident memory (VmHWM) of every
# rank. Passes when |f_heat[6]| <= 1e-10 at every checkpoint and the largest rank's peak after
# 10^5 steps is within 5 % of its value after 10^4 steps. docs/hardening.md "Soak".
#
#   tests/liggghts/soak.sh [EXE [WORK [NP [STEPS]]]]   (defaults build/src_fix_ibd/liggghts/liggghts-ibd,
#                                                       /tmp/ibd-soak, 4, 100000)
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=$(realpath "${1:-$root/build/src_fix_ibd/liggghts/liggghts-ibd}")
work=${2:-/tmp/ibd-soak}
np=${3:-4}
steps=${4:-100000}
every=10000
mkdir -p "$work"
deck=$work/in.soak
log=$work/log.soak
ledger=$work/soak_checkpoints.txt

# The discharge deck up to its first run, then one run per checkpoint with the floor open;
# rank 0 sleeps 3 s after each (the others wait for it) so that the ranks' VmHWM is sampled.
sed -n '1,/^run /p' "$root/liggghts_inputs/in.discharge" | sed '$d' | grep -v '^dump\|^dump_modify' > "$deck"
cat >> "$deck" <<DECK
thermo          $every
run             $every
shell           sleep 3
unfix           floor
variable        k loop $((steps / every - 1))
label           more
run             $every
shell           sleep 3
next            k
jump            SELF more
DECK

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
cd "$work"
nice mpirun -np "$np" "$exe" -in "$deck" -log "$log" -echo none -var out "$work" > "$work/screen" 2>&1 &
mpirun_pid=$!
echo "# step  atoms  heat[6]  peak_rss_MB_per_rank" > "$ledger"
seen=0
rank_hwm() {  # VmHWM (MB) of the ranks, children of mpirun
    for pid in $(pgrep -P "$mpirun_pid"); do
        awk '/^VmHWM:/ {printf "%.1f ", $2 / 1024}' "/proc/$pid/status" 2>/dev/null
    done
}
while kill -0 "$mpirun_pid" 2>/dev/null; do
    sleep 1
    # Thermo rows: step atoms f_heat f_heat[2] f_heat[3] f_heat[5] f_heat[6] ...
    while read -r step atoms heat6; do
        if [ "$step" -gt "$seen" ] && [ $((step % every)) -eq 0 ] && [ "$step" -gt 0 ]; then
            echo "$step $atoms $heat6 $(rank_hwm)" >> "$ledger"
            seen=$step
        fi
    done < <(awk '$1 ~ /^[0-9]+$/ && NF >= 9 {print $1, $2, $7}' "$log" 2>/dev/null)
done
wait "$mpirun_pid"
rc=$?
cat "$ledger"
if [ "$rc" -ne 0 ]; then
    echo "FAIL: liggghts-ibd exited $rc (see $log)"
    exit 1
fi
python3 - "$ledger" "$steps" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
steps = int(sys.argv[2])
worst = max(abs(float(r[2])) for r in rows)
first = max(float(x) for x in rows[0][3:]) if len(rows[0]) > 3 else float("nan")
last = max(float(x) for x in rows[-1][3:]) if len(rows[-1]) > 3 else float("nan")
growth = last / first - 1
print("checkpoints %d (last step %s of %d); max |f_heat[6]| = %.3g; largest rank peak RSS %.1f MB at "
      "step %s, %.1f MB at step %s (%+.2f %%)" % (len(rows), rows[-1][0], steps, worst, first, rows[0][0],
                                                   last, rows[-1][0], 100 * growth))
ok = worst <= 1e-10 and abs(growth) <= 0.05 and int(rows[-1][0]) == steps
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
