#!/usr/bin/env bash
# A test of the tests: each mutant of the QP assembly (control/motion_force_qp.cc)
# removes or changes one term of (20); motion_force_qp_test must fail on every
# one. The unmutated file must pass first, so a mutant "caught" by a broken
# build cannot count.
# Usage: qp_assembly_mutation_test.sh CXX SOURCE_DIR EIGEN_INCLUDE_DIR
set -euo pipefail
cxx=$1 src=$2 eigen=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/src/control"
cp "$src"/control/*.h "$work/src/control/"
flags=(-std=c++17 -O1 -DNDEBUG -I"$work/src" -isystem "$eigen")
"$cxx" "${flags[@]}" -c "$src/tests/control/motion_force_qp_test.cc" -o "$work/test.o"

# Builds the (possibly mutated) assembly and runs the test; 0 when it passes.
passes() {
  "$cxx" "${flags[@]}" -c "$work/src/control/motion_force_qp.cc" -o "$work/qp.o" &&
    "$cxx" "$work/test.o" "$work/qp.o" -lgtest -lgtest_main -pthread -o "$work/t" &&
    "$work/t" >/dev/null 2>&1
}

original="$src/control/motion_force_qp.cc"
cp "$original" "$work/src/control/motion_force_qp.cc"
passes || { echo "the unmutated assembly fails its test" >&2; exit 1; }

# name|perl substitution on the assembly
mutants=(
  "no row scale on b|s/qp\.b \*= form\.row_scale;//"
  "no row scale on E|s/qp\.E \*= form\.row_scale;//"
  "no damping rho|s/qp\.rho = form\.rho;/qp.rho = 0.0;/"
  "no objective c|s/qp\.c = form\.optimise \?/qp.c = false ?/"
  "no force-rate term in the force row|s/\(nrm\.dot\(r\.Fdot_d\) - /(0.0 - /"
  "force row not divided by k_f|s/nrm\.dot\(s\.F - r\.F_d\)\) \/ k_f;/nrm.dot(s.F - r.F_d));/"
  "no tangent feedback|s/\(r\.xdot_d - gains\.k \* \(s\.x - r\.x_d\)\)/(r.xdot_d)/"
  "orientation rows unscaled|s/E << qp\.E, scale \* rows;/E << qp.E, rows;/"
  "escape bounds with beta|s/CalcVelocityBounds\(s, bounds, gains\.alpha/CalcVelocityBounds(s, bounds, gains.beta/"
  "torque-rate rows with alpha|s/CalcTorqueRateConstraint\(s, r, bounds, gains\.beta/CalcTorqueRateConstraint(s, r, bounds, gains.alpha/"
)
survived=0
for m in "${mutants[@]}"; do
  name=${m%%|*} expr=${m#*|}
  perl -pe "$expr" "$original" >"$work/src/control/motion_force_qp.cc"
  if cmp -s "$original" "$work/src/control/motion_force_qp.cc"; then
    echo "mutant not applied (the code changed?): $name" >&2
    survived=$((survived + 1))
  elif passes; then
    echo "mutant survived: $name" >&2
    survived=$((survived + 1))
  else
    echo "mutant killed: $name"
  fi
done
((survived == 0))
