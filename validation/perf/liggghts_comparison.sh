#!/usr/bin/env bash
# Tumbler against LIGGGHTS 3.8 (Debian package `liggghts`) on the same pilot-mill slice in
# steady state: Tumbler settles the charge and turns the mill until it is steady
# (charge_benchmark's criterion), measures itself on 1 and 2 threads from that state, and
# writes it (positions, velocities, spins) with the liner triangles at the shell's angle; LIGGGHTS
# reads it and turns on from there. Same Hertz normal force with tangential history, Young's
# modulus, Poisson ratio, restitution, friction, time step and Verlet skin, the mill at 73% of
# critical. One JSON line per run, then the ratios.
#   validation/perf/liggghts_comparison.sh [BUILD_DIR] [PARTICLES] [STEPS]
# The damping of the two Hertz laws differs in form (LIGGGHTS: 2 sqrt(5/6) beta sqrt(S_n m*),
# Tumbler: calibrated to give e exactly); the cost of a contact is the same. LIGGGHTS starts
# without the contacts' tangential history and runs 200 steps before it is timed.
set -euo pipefail
build="${1:-build-charge}"
particles="${2:-10000}"
steps="${3:-6000}"
bench="$build/validation/perf/charge_benchmark"
command -v liggghts > /dev/null || { echo "liggghts is not installed (apt-get install liggghts)"; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$bench" --particles "$particles" --steps "$steps" --threads 1,2 --write-liggghts "$work" \
  > "$work/tumbler.jsonl" 2> "$work/tumbler.log" || { echo "charge_benchmark failed:"; tail -5 "$work/tumbler.log"; exit 1; }
info=$(grep '"wrote"' "$work/tumbler.jsonl")
dt=$(echo "$info" | sed 's/.*"dt":\([^,]*\),.*/\1/')
omega=$(echo "$info" | sed 's/.*"omega":\([^,]*\),.*/\1/')
skin=$(echo "$info" | sed 's/.*"skin":\([^}]*\)}.*/\1/')
grep '"benchmark"' "$work/tumbler.jsonl"
period=$(/usr/bin/python3 -c "import math; print(2 * math.pi / $omega)")

cat > "$work/in.mill" <<IN
atom_style granular
atom_modify map array
boundary f f p
newton off
communicate single vel yes
units si
read_data particles.data
neighbor $skin bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e8 1e8
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.9 0.9 0.9
pair_style gran model hertz tangential history
pair_coeff * *
timestep $dt
fix gravity all gravity 9.81 vector 0.0 -1.0 0.0
fix liner all mesh/surface file liner.stl type 2
fix walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes liner
fix turn all move/mesh mesh liner rotate origin 0. 0. 0. axis 0. 0. 1. period $period
fix integrate all nve/sphere
thermo 1000
run 200
run $steps
IN

for ranks in 1 2; do
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np $ranks liggghts -in in.mill -log none > "lig_$ranks.log" 2>&1) ||
    { echo "LIGGGHTS failed:"; tail -20 "$work/lig_$ranks.log"; exit 1; }
  line=$(grep "Loop time of" "$work/lig_$ranks.log" | tail -1)
  # "Loop time of T on P procs for N steps with M atoms, finish time ..."
  seconds=$(echo "$line" | sed 's/Loop time of \([^ ]*\) on.*/\1/')
  atoms=$(echo "$line" | sed 's/.* with \([0-9]*\) atoms.*/\1/')
  rate=$(/usr/bin/python3 -c "print($atoms * $steps / $seconds)")
  echo "{\"benchmark\":\"liggghts_mill\",\"ranks\":$ranks,\"particles\":$atoms,\"steps\":$steps,\"seconds\":$seconds,\"particle_steps_per_s\":$rate}" | tee "$work/liggghts_$ranks.json"
done
/usr/bin/python3 - "$work" <<'PY'
import json, sys, os
w = sys.argv[1]
tumbler = {}
for line in open(os.path.join(w, "tumbler.jsonl")):
    r = json.loads(line)
    if r.get("benchmark") == "charge_mill":
        tumbler[r["threads"]] = r["particle_steps_per_s"]
for n in (1, 2):
    t = tumbler[n]
    l = json.load(open(os.path.join(w, f"liggghts_{n}.json")))["particle_steps_per_s"]
    print(json.dumps({"comparison": "tumbler_over_liggghts", "cores": n, "tumbler": t, "liggghts": l, "ratio": t / l}))
PY
