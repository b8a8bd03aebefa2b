#!/usr/bin/env bash
# brvean across MPI processes, run by ctest (label mpi) when brvean
# is built with MPI and mpirun exists:
#  - sweep and batch under `mpirun -n 2` write byte-identical tables (and row
#    folders) to one process's;
#  - more ranks than runs (3 ranks, 2 runs): the same table, a warning;
#  - bad input under mpirun: exit 2, one error line (not one per rank), the
#    output directory untouched;
#  - wim under mpirun -n 2 (time blocks dealt over the ranks) writes the same
#    vehicles.csv and accuracy.yaml as one process;
#  - a command that does not split over ranks is refused under mpirun -n 2.
# Usage: mpi_test.sh BRVEAN SOURCE_DIR
set -euo pipefail
B="$1"; SRC="$2"
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
cd "$W"
MPI="mpirun --oversubscribe --allow-run-as-root"
fail() { echo "FAIL: $*"; exit 1; }
export OMPI_MCA_rmaps_base_oversubscribe=1

# sweep: 12 runs of the 20 m beam (Table 1), 1 process vs 2 ranks.
SW="sweep $SRC/configs/table1_20m_beam.yaml --vary vehicles[0].speed=5:30:6 --vary road.roughness.seed=1:2:2 -q"
$B $SW -o one -j 1
$MPI -n 2 $B $SW -o two
cmp one/sweep.csv two/sweep.csv || fail "sweep.csv differs between 1 process and 2 ranks"
[ "$(ls -A two)" = "$(printf 'sweep.csv\nsweep.yaml')" ] || fail "sweep under MPI left: $(ls -A two)"
grep -q "processes: 2" two/sweep.yaml || fail "sweep.yaml does not say 2 processes"
echo "sweep: 12 runs, 2 ranks = 1 process (sweep.csv byte-identical)"

# More ranks than runs: 3 ranks, 2 runs.
$B sweep $SRC/configs/table1_20m_beam.yaml --vary vehicles[0].speed=10:20:2 -q -o few1
$MPI -n 3 $B sweep $SRC/configs/table1_20m_beam.yaml --vary vehicles[0].speed=10:20:2 -o few3 2> few3.err
cmp few1/sweep.csv few3/sweep.csv || fail "3 ranks for 2 runs: sweep.csv differs"
grep -q "3 processes for 2 runs" few3.err || fail "no warning for idle ranks: $(cat few3.err)"
echo "sweep: 3 ranks for 2 runs = 1 process, warned"

# batch: the shipped Test 3 record four times (Moses, two speeds, two ids each).
cp "$SRC/datasets/ma_tau_wai/test3_synthetic.csv" rec.csv
printf 'id,record,speed\nt1,rec.csv,8.0\nt2,rec.csv,7.9\nt3,rec.csv,8.1\nt4,rec.csv,8.0\n' > m.csv
BA="batch m.csv $SRC/configs/ma_tau_wai_identify.yaml --set identification.method=moses -q"
$B $BA -o b1 -j 1
$MPI -n 2 $B $BA -o b2
cmp b1/batch.csv b2/batch.csv || fail "batch.csv differs between 1 process and 2 ranks"
for r in t1 t2 t3 t4; do
  for f in forces.csv fit.csv batch_row.yaml; do cmp "b1/$r/$f" "b2/$r/$f" || fail "batch $r/$f differs"; done
done
echo "batch: 4 records, 2 ranks = 1 process (batch.csv and every row's files byte-identical)"

# wim: the shipped 2-minute record in 20 s blocks (6 blocks over 2 ranks).
WI="wim $SRC/configs/wim_20m_beam.yaml --set wim.block=20 -q"
$B $WI -o w1
$MPI -n 2 $B $WI -o w2
for f in vehicles.csv accuracy.yaml; do cmp "w1/$f" "w2/$f" || fail "wim $f differs between 1 process and 2 ranks"; done
echo "wim: 6 blocks, 2 ranks = 1 process (vehicles.csv and accuracy.yaml byte-identical)"

# Bad input under mpirun: one line, status 2, nothing written.
mkdir keep && echo earlier > keep/k.txt
set +e
$MPI -n 2 $B sweep $SRC/configs/table1_20m_beam.yaml --vary vehicles[0].sped=1:2:2 -o keep 2> bad.err
status=$?
set -e
[ "$status" -eq 2 ] || fail "bad sweep under mpirun: status $status (want 2): $(cat bad.err)"
[ "$(grep -c 'brvean: error' bad.err)" -eq 1 ] || fail "bad sweep under mpirun: not one error line: $(cat bad.err)"
[ "$(ls -A keep)" = "k.txt" ] || fail "bad sweep under mpirun changed the output directory: $(ls -A keep)"
printf 'record\nnope.csv\n' > bad.csv
set +e
$MPI -n 2 $B batch bad.csv $SRC/configs/ma_tau_wai_identify.yaml -o keep 2> bad2.err
status=$?
$MPI -n 2 $B simulate $SRC/configs/table1_20m_beam.yaml -o keep 2> bad3.err
status3=$?
set -e
[ "$status" -eq 2 ] && [ "$(grep -c 'brvean: error' bad2.err)" -eq 1 ] || fail "bad manifest under mpirun: $status $(cat bad2.err)"
[ "$status3" -eq 2 ] && grep -q "only sweep, batch and wim" bad3.err || fail "simulate under mpirun -n 2: $status3 $(cat bad3.err)"
[ "$(ls -A keep)" = "k.txt" ] || fail "bad input under mpirun changed the output directory: $(ls -A keep)"
echo "bad input under mpirun: status 2, one line, output directory untouched"
echo "mpi_test: all passed"
