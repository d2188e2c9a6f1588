#!/usr/bin/env bash
# tests/cli/replay_test.sh BIN SOURCE_DIR — `infobot replay` and `infobot report`'s report.html in a
# real browser (headless Chromium, tests/cli/browser_check.py): one small trained run per scenario
# family (particles with the listener gate, a grid, an Atari-like game, a MuJoCo task), each
# replayed and opened; the report page of the same experiment opened; refusals in one line.
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; shift; for f in "$@"; do [ -f "$f" ] && tail -20 "$f"; done; fail=1; }
check_page() {  # check_page NAME KIND FILE [--messages]
  local name=$1
  shift
  if /usr/bin/python3 "$src/tests/cli/browser_check.py" "$@" >"$name.check" 2>&1; then ok "$name"; else bad "$name" "$name.check"; fi
}

cat >exp.json <<'JSON'
{
  "name": "replay_test",
  "scenario": {"name": "gridworld/tmaze"},
  "agent": {"algorithm": "a2c", "network": {"actor_hidden": [32], "critic_hidden": [32]}},
  "budget": {"env_steps": 4000, "num_envs": 4},
  "evaluation": {"every": 4000, "episodes": 2},
  "log": {"every": 2000},
  "checkpoint": {"every": 4000},
  "seeds": 1,
  "variants": {
    "particles": {"scenario": {"name": "particles/reference"},
                  "agent": {"network": {"prior": "learned"}, "options": {"beta": 0.01},
                            "comm": {"mode": "gate", "tau": 0.0001}}},
    "grid": {},
    "atari": {"scenario": {"name": "atari/breakout"}},
    "control": {"scenario": {"name": "control/hopper"}}
  }
}
JSON
"$bin" run exp.json --jobs 2 >run.out 2>run.err && ok train || bad train run.out run.err

for family in particles grid atari control; do
  ckpt=runs/replay_test/$family/seed-0/checkpoints/latest.pt
  if "$bin" replay "$ckpt" --episodes 2 --out "$family.html" >"$family.out" 2>"$family.err" &&
     grep -q "wrote $family.html (2 episode(s)" "$family.out"; then ok "replay-$family"; else bad "replay-$family" "$family.out" "$family.err"; fi
  extra=()
  [ "$family" = particles ] && extra=(--messages)
  check_page "browser-replay-$family" replay "$family.html" "${extra[@]}"
done

# The checker itself fails a broken page: a script error, and a page that fetches from the network.
sed 's/^function drawFrame(indices) {$/function drawFrame(indices) { noSuchFunction();/' grid.html >broken.html
/usr/bin/python3 "$src/tests/cli/browser_check.py" replay broken.html >broken.check 2>&1
[ $? = 1 ] && grep -q "script errors" broken.check && ok checker-sees-script-errors || bad checker-sees-script-errors broken.check
sed 's|<title>infobot replay</title>|<title>infobot replay</title><link rel="stylesheet" href="https://cdn.example.org/x.css">|' grid.html >online.html
/usr/bin/python3 "$src/tests/cli/browser_check.py" replay online.html >online.check 2>&1
[ $? = 1 ] && grep -q "names a network resource" online.check && ok checker-sees-network || bad checker-sees-network online.check

# The default file is <run>/replay.html; an existing file is kept without --force.
"$bin" replay runs/replay_test/grid/seed-0/checkpoints/latest.pt >d.out 2>d.err &&
  [ -s runs/replay_test/grid/seed-0/replay.html ] && ok replay-default-file || bad replay-default-file d.out d.err
"$bin" replay runs/replay_test/grid/seed-0/checkpoints/latest.pt >e.out 2>e.err
rc=$?
[ $rc = 2 ] && grep -q "already exists; pass --force" e.err && [ "$(wc -l <e.err)" = 1 ] && ok replay-no-overwrite ||
  bad "replay-no-overwrite (exit $rc)" e.err
"$bin" replay runs/replay_test/grid/seed-0/checkpoints/missing.pt >m.out 2>m.err
[ $? = 1 ] && grep -q "no checkpoint at" m.err && ok replay-missing || bad replay-missing m.err

# report.html: the tables, the plots embedded, the replay written above linked; opened in the browser.
if "$bin" report runs/replay_test >rep.out 2>rep.err && grep -q "wrote runs/replay_test/report.html" rep.out &&
   grep -q 'href="grid/seed-0/replay.html"' runs/replay_test/report.html; then ok report-html; else bad report-html rep.out rep.err; fi
grep -q "report.html" run.out && ok run-writes-report-html || bad run-writes-report-html run.out
check_page browser-report report runs/replay_test/report.html

exit $fail
