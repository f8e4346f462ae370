# Shared by the sharded-study tests: a small study of four runs, its output
# run whole, and the check that a merged output equals it.
# Sourced with MFSTUDY (the program) and WORK (an empty folder) set.

# planar_fixed_point of the paper study, 0.7 s, swept over two gains: 4 runs.
make_study() {
  local src
  src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  jq --arg urdf "$src/data/robots/planar4.urdf" '
    .study = "sharded" |
    .cases = [.cases[0] | del(.paper) | .robot.urdf = $urdf |
              .duration_s = 0.7 | .settle_s = 0.6 |
              .sweep = {grid: {"gains.k": [6, 8]}}]' \
    "$src/data/studies/paper.json" > "$WORK/study.json"
  "$MFSTUDY" run "$WORK/study.json" --out "$WORK/whole" -q --jobs 2
}

# results.json without wall times, keys sorted.
without_wall_times() {
  jq -S 'walk(if type == "object"
              then with_entries(select(.key | endswith("wall_s") | not))
              else . end)' "$1/results.json"
}

# The merged output $1 equals the whole study's: results and every file.
expect_equal_to_whole() {
  diff <(without_wall_times "$WORK/whole") <(without_wall_times "$1")
  diff -r "$WORK/whole/runs" "$1/runs"
  diff -r "$WORK/whole/config" "$1/config"
  diff -r "$WORK/whole/figures" "$1/figures"
  diff -r "$WORK/whole/frames" "$1/frames"
  [ "$(jq '[.cases[].runs[]] | length' "$1/results.json")" = 4 ]
}
