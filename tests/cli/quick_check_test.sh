#!/usr/bin/env bash
# tests/cli/quick_check_test.sh BIN SOURCE_DIR BUILD_TYPE — the README's quick check, run to the
# end: `infobot run scenarios/presets/tmaze_compare.json` must print the README's table. A seed
# gives one trajectory per machine, matmul backend and build (docs/algorithms.md), so the table is
# compared digit for digit in the Release build (what the README's commands build) where the runs'
# kernels are the ones the README documents (each run's summary.json names them: libxsmm's JIT
# kernels for DOCUMENTED_TARGET below). Elsewhere (another CPU, or the sanitizer build, whose
# compiler flags round the element-wise kernels differently) only what the README concludes is
# checked: every variant solves the maze (eval success >= 0.9) and the KL without its cost is over
# 10x the KL with it.
set -u
bin=$1
src=$2
build_type=${3:-}
DOCUMENTED_TARGET="libxsmm: libxsmm 1.17, JIT kernels for cpx (CPUID)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
if ! "$bin" run "$src/scenarios/presets/tmaze_compare.json" >run.log 2>&1; then
  echo "FAIL quick check: infobot run failed"; tail -20 run.log; exit 1
fi
report=runs/tmaze_compare/report.md
# The README's rows; its "success (training window)" is the report's "success" (the training
# episodes' window, beside the final evaluation's eval/train/success).
grep -E '^\| (runs|eval/train/kl|eval/train/success|success) \|' "$report" |
  sed 's/^| success |/| success (training window) |/' >got.txt
grep -E '^\| (runs|eval/train/kl|eval/train/success|success \(training window\)) \|' "$src/README.md" >want.txt
if [ "$(wc -l <want.txt)" -ne 4 ]; then
  echo "FAIL quick check: README.md has $(wc -l <want.txt) of the table's 4 rows"; exit 1
fi
targets=$(sed -n 's/.*"matmul": "\(.*\)",*$/\1/p' runs/tmaze_compare/*/seed-*/summary.json | sort -u)
if [ -z "$targets" ]; then
  echo "FAIL quick check: the runs' summary.json name no matmul backend (\"matmul\")"; exit 1
fi
if [ "$targets" = "$DOCUMENTED_TARGET" ] && [ "$build_type" = "Release" ]; then
  if ! diff -u want.txt got.txt; then
    echo "FAIL quick check: the report differs from README.md's table (diff above: - README, + this run)"
    exit 1
  fi
  echo "quick check: the report equals README.md's table digit for digit ($targets)"
  exit 0
fi
echo "quick check: this build ($build_type) runs '$targets'; the README's table is from the Release build on '$DOCUMENTED_TARGET': checking the conclusions only"
mean() {  # the mean of a metric's row for a variant column (baseline 1, infobot 2, zero_kl 3)
  grep -E "^\| $1 \|" "$report" | awk -F'|' -v c="$2" '{ split($(c + 2), a, " "); print a[1] }'
}
fail=0
for c in 1 2 3; do
  s=$(mean "eval/train/success" "$c")
  awk -v s="$s" 'BEGIN { exit !(s >= 0.9) }' || { echo "FAIL quick check: variant $c success $s < 0.9"; fail=1; }
done
kl_infobot=$(mean "eval/train/kl" 2) kl_zero=$(mean "eval/train/kl" 3)
awk -v a="$kl_infobot" -v b="$kl_zero" 'BEGIN { exit !(b > 10 * a) }' ||
  { echo "FAIL quick check: zero_kl's KL $kl_zero is not over 10x infobot's $kl_infobot"; fail=1; }
[ $fail -eq 0 ] && echo "quick check: every variant solves the maze; KL $kl_infobot with its cost, $kl_zero without"
exit $fail
