#!/usr/bin/env bash
# ibd-solo: every bad argument gives exit status 2 and a message naming it; --json has the
# documented fields; an instability is reported, never written as NaN.
set -u
solo=$1
fail=0
base=(--shape 1,1,1,2 --grid 6 --init 1 --t-end 0.01)
expect_exit() {  # expect_exit STATUS TEXT_IN_MESSAGE args...: ibd-solo exits STATUS, saying TEXT
    local status=$1 want=$2; shift 2
    local out rc
    out=$("$solo" "$@" 2>&1); rc=$?
    if [[ $rc -ne $status || "$out" != *"$want"* ]]; then
        echo "FAIL: '$*' -> rc $rc (want $status), message lacks '$want': ${out%%$'\n'*}"; fail=1
    fi
}
expect_bad() { expect_exit 2 "$@"; }  # expect_bad NAME_IN_MESSAGE args...
expect_bad --shape --grid 6 --init 1 --t-end 1
expect_bad --shape --shape 1,1,1 --grid 6 --init 1 --t-end 1
expect_bad "m = 1.5" --shape 1,1,1,1.5 --grid 6 --init 1 --t-end 1
expect_bad "a = -1" --shape -1,1,1,2 --grid 6 --init 1 --t-end 1
expect_bad "n2 = 1.5" --shape 1,1,1,4,1.5 --grid 6 --init 1 --t-end 1
expect_bad "n2 = 0" --shape 1,1,1,4,0 --grid 6 --init 1 --t-end 1
expect_bad --shape --shape 1,1,1,4,3,2 --grid 6 --init 1 --t-end 1
expect_bad --grid --shape 1,1,1,2 --grid 2 --init 1 --t-end 1
expect_bad --grid --shape 1,1,1,2 --grid x --init 1 --t-end 1
expect_bad --k "${base[@]}" --k -3
expect_bad --rho "${base[@]}" --rho 0
expect_bad --cp "${base[@]}" --cp abc
expect_bad --t-end --shape 1,1,1,2 --grid 6 --init 1 --t-end -1
expect_bad --dt "${base[@]}" --dt 0
expect_bad --scheme "${base[@]}" --scheme leapfrog
expect_bad --precision "${base[@]}" --precision half
expect_bad "top" "${base[@]}" --bc top:dirichlet:1
expect_bad "robin" "${base[@]}" --bc all:robin:1
expect_bad --reference "${base[@]}" --reference cube
expect_bad --reference --shape 1,1,2,2 --grid 6 --init 1 --t-end 0.01 --bc all:dirichlet:0 --reference sphere
expect_bad --bogus "${base[@]}" --bogus 1
expect_bad --init --shape 1,1,1,2 --grid 6 --t-end 1 --init
# Heat generated inside (docs/sources.md): bad values name their flag.
expect_bad --source "${base[@]}" --source inf
expect_bad --source "${base[@]}" --source hot
expect_bad --source-total "${base[@]}" --source-total nan
expect_bad "--arrhenius" "${base[@]}" --arrhenius 1,2
expect_bad "Q = -1" "${base[@]}" --arrhenius -1,1e10,8e4
expect_bad "--arrhenius '1,nan,8e4': 'nan' is not a finite number" "${base[@]}" --arrhenius 1,nan,8e4
expect_bad "E = -8" "${base[@]}" --arrhenius 1,1,-8
expect_bad --stop-above "${base[@]}" --stop-above -5
expect_bad "not symmetric" "${base[@]}" --k-tensor 1,0.5,0,0,1,0,0,0,1
expect_bad "not positive definite" "${base[@]}" --k-tensor 1,1,1,2,0,0
expect_bad "--k-tensor" "${base[@]}" --k-tensor 1,1
expect_bad "replaces --k" "${base[@]}" --k 2 --k-tensor 1,1,1,0,0,0
expect_bad "--k-table k table: entry 2: temperature 1 K does not increase" "${base[@]}" --k-table 2:1,1:2
expect_bad "--k-table k table: entry 1: k = 0" "${base[@]}" --k-table 1:0
expect_bad "--k-table '1' is not T:k" "${base[@]}" --k-table 1
expect_bad "--cp-table c_p table: entry 2: c_p = nan" "${base[@]}" --cp-table 1:2,3:nan
expect_bad "--cp-table replaces --cp" "${base[@]}" --cp 2 --cp-table 1:2
expect_bad "--scheme scheme 'trbdf2' does not run with temperature-dependent properties" "${base[@]}" --k-table 1:2 --scheme trbdf2
out=$("$solo" "${base[@]}" --source 6 --json 2>&1)
for key in generated_J generated_W volume_m3 surface_m2 stopped t_reached; do
    [[ "$out" == *"\"$key\""* ]] || { echo "FAIL: --json lacks $key: $out"; fail=1; }
done
# Integers that do not fit are refused, never wrapped; temperatures are absolute (K >= 0).
expect_bad "--threads '4294967297' is larger than" "${base[@]}" --threads 4294967297
expect_bad "--grid '99999999999999999999' is larger than" --shape 1,1,1,2 --grid 99999999999999999999 --init 1 --t-end 1
expect_bad "--grid '2000' is larger than 1024" --shape 1,1,1,2 --grid 2000 --init 1 --t-end 1
expect_bad "--max-sweeps" "${base[@]}" --max-sweeps 0
expect_bad "--init '-1' is not an absolute temperature" --shape 1,1,1,2 --grid 6 --init -1 --t-end 1
expect_bad "--init 'nan'" --shape 1,1,1,2 --grid 6 --init nan --t-end 1
expect_bad "is not an absolute temperature" "${base[@]}" --bc all:dirichlet:-3
expect_bad "is not an absolute temperature" "${base[@]}" --bc all:robin:5:-1
expect_bad "output intervals, more than" --shape 1,1,1,2 --grid 6 --init 1 --t-end 1e20 --dt 1

# A step the scheme would need too many sweeps for stops with exit 3 and the number, before any
# work (the sub-step count cannot overflow): --t-end 1e20 in one interval, and the 10:1:1 rkl2
# case of 0.1 x the diffusion time at grid 32 under a lowered --max-sweeps.
expect_stop() { expect_exit 3 "$@"; }  # expect_stop TEXT_IN_MESSAGE args...
expect_stop "more than the limit of 10000000" --shape 1,1,1,2 --grid 6 --init 1 --t-end 1e20 --bc all:dirichlet:0
expect_stop "more than the limit of 20000" --shape 10,1,1,2 --grid 32 --k 1 --rho 1 --cp 1 --init 0 \
    --t-end 1 --dt 0.1 --scheme rkl2 --bc +x:dirichlet:1 --bc rest:neumann:0 --max-sweeps 20000
# The same case at grid 16 runs, inside [0, 1] widened by rkl2's documented excursion (0.6).
json=$("$solo" --shape 10,1,1,2 --grid 16 --k 1 --rho 1 --cp 1 --init 0 --t-end 1 --dt 0.1 --scheme rkl2 \
    --bc +x:dirichlet:1 --bc rest:neumann:0 --json) || { echo "FAIL: rkl2 grid 16 exits $?"; fail=1; }
/usr/bin/python3 -c "import json,sys; d=json.loads(sys.argv[1]); sys.exit(0 if -0.6 <= d['min_T'] and d['max_T'] <= 1.6 else 1)" "$json" ||
    { echo "FAIL: rkl2 grid 16 outside [-0.6, 1.6]: $json"; fail=1; }

json=$("$solo" "${base[@]}" --bc all:dirichlet:0 --reference sphere --json)
for key in center_T mean_T min_T max_T energy_J energy_rel_drift steps sweeps dt dt_stable wall_s max_abs_err l2_err; do
    [[ "$json" == *"\"$key\":"* ]] || { echo "FAIL: --json lacks $key: $json"; fail=1; }
done
[[ "$json" != *nan* && "$json" != *NaN* ]] || { echo "FAIL: NaN in $json"; fail=1; }
# Two exponents (n1 = 3 of z, n2 = 8 of x-y, five numbers): runs and reports finite values.
json=$("$solo" --shape 1,0.8,0.6,3,8 --grid 6 --init 1 --t-end 0.01 --bc +x:dirichlet:2 --json) ||
    { echo "FAIL: --shape 1,0.8,0.6,3,8 exits $?"; fail=1; }
[[ "$json" == *'"energy_J":'* && "$json" != *nan* ]] || { echo "FAIL: two-exponent run: $json"; fail=1; }
if [[ $fail -eq 0 ]]; then echo "ibd-solo CLI: 1 passed, 0 failed"; else echo "ibd-solo CLI: 0 passed, 1 failed"; fi
exit $fail
