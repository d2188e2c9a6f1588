#!/usr/bin/env bash
# tests/cli/run_test.sh BIN SOURCE_DIR — `infobot run` end to end on a small A2C tmaze experiment:
# run folders and their files, the report, refusing to overwrite, --resume after SIGKILL giving the
# same final metrics as an uninterrupted run, Ctrl-C (SIGINT) checkpointing, --force, a changed
# experiment refused on --resume, `infobot eval`, and one-line errors for unwritable folders.
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; shift; for f in "$@"; do [ -f "$f" ] && tail -20 "$f"; done; fail=1; }
py=/usr/bin/python3

cat >exp.json <<'JSON'
{
  "name": "cli_run",
  "scenario": {"name": "gridworld/tmaze"},
  "agent": {"algorithm": "a2c", "network": {"actor_hidden": [32], "critic_hidden": [32]}},
  "budget": {"env_steps": 24000, "num_envs": 8},
  "evaluation": {"every": 8000, "episodes": 16, "scenarios": {"left": {"params": {"goal_side": "left"}}}},
  "checkpoint": {"every": 4000},
  "log": {"every": 2000},
  "seeds": 2,
  "reference": {"metric": "eval/train/success", "value": 1.0, "source": "made up for the test"},
  "variants": {"infobot": {}, "baseline": {"agent": {"network": {"bottleneck": "none"}}}}
}
JSON

# 1. A fresh run: 2 variants x 2 seeds, all files, the report.
"$bin" run exp.json --jobs 2 >run1.out 2>run1.err; rc=$?
run=runs/cli_run/infobot/seed-1
if [ $rc = 0 ] && [ -s $run/config.json ] && [ -s $run/metrics.csv ] && [ -s $run/metrics.jsonl ] &&
   [ -s $run/checkpoints/latest.pt ] && grep -q '"complete"' $run/summary.json && [ -s runs/cli_run/report.md ] &&
   [ -s runs/cli_run/report.csv ] && grep -q "paper 1" runs/cli_run/report.md; then ok run-files; else bad run-files run1.out run1.err; fi
[ "$(wc -l <$run/metrics.csv)" = 13 ] && ok metrics-rows || bad "metrics-rows: $(wc -l <$run/metrics.csv) lines" $run/metrics.csv
if $py -c "import matplotlib" 2>/dev/null; then
  [ -s runs/cli_run/plots/eval_train_success.png ] && ok plots || bad plots run1.out
fi
# The resolved config of a run is itself a valid experiment.
"$bin" validate $run/config.json >/dev/null 2>&1 && ok run-config-valid || bad run-config-valid

# 2. Never overwritten without a flag; --resume on complete runs skips them.
"$bin" run exp.json >o.out 2>o.err; rc=$?
[ $rc = 2 ] && grep -q "already exist" o.err && [ "$(wc -l <o.err)" = 1 ] && ok no-overwrite || bad no-overwrite o.err
"$bin" run exp.json --resume >r.out 2>r.err && grep -q "complete" r.out && ok resume-complete || bad resume-complete r.out r.err

# 3. SIGKILL after the first checkpoint, then --resume: the same final metrics as uninterrupted.
setsid "$bin" run exp.json --variant infobot --seeds 1 --out killed >k.out 2>k.err &
pid=$!
for _ in $(seq 1 300); do
  [ -f killed/cli_run/infobot/seed-0/checkpoints/latest.json ] && break
  sleep 0.05
done
sleep 0.2
kill -9 -- -"$(ps -o pgid= -p $pid | tr -d ' ')" 2>/dev/null
wait $pid 2>/dev/null
if grep -q '"complete"' killed/cli_run/infobot/seed-0/summary.json 2>/dev/null; then
  echo "note: the run finished before it could be killed; the resume check is vacuous"
fi
"$bin" run exp.json --variant infobot --seeds 1 --out killed --resume >k2.out 2>k2.err; rc=$?
same=$($py - <<'PY'
import json
a = json.load(open("runs/cli_run/infobot/seed-0/summary.json"))
b = json.load(open("killed/cli_run/infobot/seed-0/summary.json"))
print("same" if a["final"] == b["final"] and b["status"] == "complete" else "differ: %s vs %s" % (a["final"], b["final"]))
PY
)
[ $rc = 0 ] && [ "$same" = same ] && ok resume-after-sigkill || bad "resume-after-sigkill ($same)" k2.out k2.err

# 3b. The same with the count bonus on: its visit counts are in the checkpoint, so the resumed
# run's final metrics (the bonus column among them) equal an uninterrupted run's.
# (A budget long enough that the kill lands mid-run; the check says so when it did not.)
withbonus=(--variant infobot --seeds 1 --set agent.bonus.type=count --set agent.bonus.beta=0.05
           --set budget.env_steps=240000 --set evaluation.every=80000)
"$bin" run exp.json "${withbonus[@]}" --out bonus_full >b1.out 2>b1.err
setsid "$bin" run exp.json "${withbonus[@]}" --out bonus_killed >b2.out 2>b2.err &
pid=$!
for _ in $(seq 1 300); do
  [ -f bonus_killed/cli_run/infobot/seed-0/checkpoints/latest.json ] && break
  sleep 0.05
done
kill -9 -- -"$(ps -o pgid= -p $pid | tr -d ' ')" 2>/dev/null
wait $pid 2>/dev/null
if grep -q '"complete"' bonus_killed/cli_run/infobot/seed-0/summary.json 2>/dev/null; then
  echo "note: the bonus run finished before it could be killed; its resume check is vacuous"
else
  # The killed job's summary still says "running"; nobody holds its lock, so it reads as interrupted.
  "$bin" report bonus_killed/cli_run >kr.out 2>&1
  grep -q "seed-0 (interrupted (killed?))" kr.out && ok report-sees-killed || bad report-sees-killed kr.out
  "$bin" run exp.json "${withbonus[@]}" --out bonus_killed >kn.out 2>kn.err; rc=$?
  [ $rc = 2 ] && grep -q "interrupted (killed?)" kn.err && grep -q -- "--resume" kn.err && ok run-sees-killed ||
    bad run-sees-killed kn.err
fi
"$bin" run exp.json "${withbonus[@]}" --out bonus_killed --resume >b3.out 2>b3.err; rc=$?
same=$($py - <<'PY'
import json
a = json.load(open("bonus_full/cli_run/infobot/seed-0/summary.json"))
b = json.load(open("bonus_killed/cli_run/infobot/seed-0/summary.json"))
ok = a["final"] == b["final"] and b["status"] == "complete" and a["final"].get("bonus", 0) > 0
print("same" if ok else "differ: %s vs %s" % (a["final"], b["final"]))
PY
)
[ $rc = 0 ] && [ "$same" = same ] && ok resume-after-sigkill-bonus || bad "resume-after-sigkill-bonus ($same)" b1.err b3.out b3.err

# 3b'. The learned bonuses: their networks, optimiser, running statistics, generator and (vime) replay
# pool are in the checkpoint, so a killed and resumed run ends as an uninterrupted one.
for b in icm rnd vime; do
  learned=(--variant infobot --seeds 1 --set agent.bonus.type=$b --set budget.env_steps=40000 --set evaluation.every=0)
  [ $b = vime ] && learned+=(--set agent.bonus.train_every=2000 --set agent.bonus.train_steps=20)
  "$bin" run exp.json "${learned[@]}" --out ${b}_full >${b}1.out 2>${b}1.err
  setsid "$bin" run exp.json "${learned[@]}" --out ${b}_killed >${b}2.out 2>${b}2.err &
  pid=$!
  for _ in $(seq 1 300); do
    [ -f ${b}_killed/cli_run/infobot/seed-0/checkpoints/latest.json ] && break
    sleep 0.05
  done
  kill -9 -- -"$(ps -o pgid= -p $pid | tr -d ' ')" 2>/dev/null
  wait $pid 2>/dev/null
  grep -q '"complete"' ${b}_killed/cli_run/infobot/seed-0/summary.json 2>/dev/null &&
    echo "note: the $b run finished before it could be killed; its resume check is vacuous"
  "$bin" run exp.json "${learned[@]}" --out ${b}_killed --resume >${b}3.out 2>${b}3.err; rc=$?
  same=$($py - "$b" <<'PY'
import json, sys
b = sys.argv[1]
x = json.load(open(b + "_full/cli_run/infobot/seed-0/summary.json"))
y = json.load(open(b + "_killed/cli_run/infobot/seed-0/summary.json"))
ok = x["final"] == y["final"] and y["status"] == "complete" and x["final"].get("bonus", 0) > 0
print("same" if ok else "differ: %s vs %s" % (x["final"], y["final"]))
PY
)
  [ $rc = 0 ] && [ "$same" = same ] && ok resume-after-sigkill-$b || bad "resume-after-sigkill-$b ($same)" ${b}1.err ${b}3.out ${b}3.err
done

# 3c. The same for SAC: its checkpoint holds the replay buffer, the targets and the temperature,
# so a run killed after its first checkpoint and resumed ends with an uninterrupted run's metrics.
cat >sac.json <<'JSON'
{
  "name": "cli_sac",
  "scenario": {"name": "control/point_mass"},
  "agent": {"algorithm": "sac", "network": {"actor_hidden": [32, 32], "critic_hidden": [32, 32]},
            "options": {"learning_starts": 500, "batch_size": 64}},
  "budget": {"env_steps": 6000, "num_envs": 1},
  "evaluation": {"every": 3000, "episodes": 4, "greedy": true},
  "checkpoint": {"every": 1500},
  "log": {"every": 500},
  "seeds": 1
}
JSON
"$bin" run sac.json --out sac_full >s1.out 2>s1.err
setsid "$bin" run sac.json --out sac_killed >s2.out 2>s2.err &
pid=$!
for _ in $(seq 1 600); do
  [ -f sac_killed/cli_sac/default/seed-0/checkpoints/latest.json ] && break
  sleep 0.05
done
kill -9 -- -"$(ps -o pgid= -p $pid | tr -d ' ')" 2>/dev/null
wait $pid 2>/dev/null
grep -q '"complete"' sac_killed/cli_sac/default/seed-0/summary.json 2>/dev/null &&
  echo "note: the sac run finished before it could be killed; its resume check is vacuous"
"$bin" run sac.json --out sac_killed --resume >s3.out 2>s3.err; rc=$?
same=$($py - <<'PY'
import json
a = json.load(open("sac_full/cli_sac/default/seed-0/summary.json"))
b = json.load(open("sac_killed/cli_sac/default/seed-0/summary.json"))
ok = a["final"] == b["final"] and b["status"] == "complete" and "alpha" in a["final"]
print("same" if ok else "differ: %s vs %s" % (a["final"], b["final"]))
PY
)
[ $rc = 0 ] && [ "$same" = same ] && ok resume-after-sigkill-sac || bad "resume-after-sigkill-sac ($same)" s1.err s3.out s3.err

# 4. Ctrl-C: the job finishes its update, checkpoints and exits, status 130; --resume completes it.
# (A budget it cannot finish before the signal; equality after a resume is checked above.)
long=(--variant baseline --seeds 1 --out stopped --set budget.env_steps=2000000)
"$bin" run exp.json "${long[@]}" >s.out 2>s.err &
pid=$!
for _ in $(seq 1 300); do
  [ -f stopped/cli_run/baseline/seed-0/checkpoints/latest.json ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid; rc=$?
sum=stopped/cli_run/baseline/seed-0/summary.json
if [ $rc = 130 ] && grep -q "interrupted" s.out && grep -q '"interrupted"' $sum; then ok sigint; else bad "sigint (exit $rc)" s.out s.err $sum; fi
# The hint continues exactly these runs: variant, seeds, output folder and overrides kept.
grep -qF "infobot run exp.json --variant baseline --seeds 1 --out stopped --set budget.env_steps=2000000 --resume" s.out &&
  ok resume-hint || bad resume-hint s.out
steps=$($py -c "import json; print(json.load(open('$sum'))['env_steps'])")
ck=$($py -c "import json; print(json.load(open('stopped/cli_run/baseline/seed-0/checkpoints/latest.json'))['env_steps'])")
[ "$steps" = "$ck" ] && ok sigint-checkpoint || bad "sigint-checkpoint: summary at $steps, checkpoint at $ck"
# Without latest.json the checkpoint's own counters stand: the resume continues from latest.pt.
rm stopped/cli_run/baseline/seed-0/checkpoints/latest.json
"$bin" run exp.json "${long[@]}" --set budget.env_steps=2000000 --resume --jobs 1 >s2.out 2>s2.err &
pid=$!
# Interrupt once the resumed job has logged a metrics row past the checkpoint (not after a fixed
# sleep: a sanitizer build can take longer than that to start), or after 120 s.
metrics=stopped/cli_run/baseline/seed-0/metrics.csv
for _ in $(seq 1 1200); do
  last=$(tail -n 1 $metrics 2>/dev/null | cut -d, -f1)
  [ -n "$last" ] && [ "$last" != step ] && [ "$last" -gt "$steps" ] 2>/dev/null && break
  sleep 0.1
done
kill -INT $pid
wait $pid
now=$($py -c "import json; print(json.load(open('$sum'))['env_steps'])")
[ "$now" -gt "$steps" ] && grep -q "latest.json is missing; continuing from" stopped/cli_run/baseline/seed-0/log.txt &&
  ok resume-continues ||
  bad "resume-continues: $steps -> $now" s2.out s2.err
# Metrics rows but no checkpoint: --resume refuses rather than dropping the rows.
rows=$(wc -l <$metrics)
rm -r stopped/cli_run/baseline/seed-0/checkpoints
"$bin" run exp.json "${long[@]}" --resume >s3.out 2>s3.err; rc=$?
[ $rc = 1 ] && grep -q "but no checkpoint" s3.err && [ "$(wc -l <$metrics)" = "$rows" ] && ok resume-no-checkpoint ||
  bad "resume-no-checkpoint (exit $rc)" s3.out s3.err

# 4b. Ctrl-C on an update that logs: its row is written before the checkpoint, so after --resume
# the rows continue without a gap (every update logs here: 8 envs x 5 steps = 40).
every=(--variant baseline --seeds 1 --out gapless --set budget.env_steps=400000 --set log.every=40
       --set evaluation.every=0 --set checkpoint.every=400000)
"$bin" run exp.json "${every[@]}" >g.out 2>g.err &
pid=$!
gm=gapless/cli_run/baseline/seed-0/metrics.csv
for _ in $(seq 1 1200); do
  [ -f $gm ] && [ "$(wc -l <$gm)" -gt 50 ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid; rc=$?
"$bin" run exp.json "${every[@]}" --resume --jobs 1 >g2.out 2>g2.err &
pid=$!
for _ in $(seq 1 1200); do
  [ "$(wc -l <$gm)" -gt 200 ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid
gap=$($py - "$gm" <<'PY'
import csv, sys
steps = [int(float(r["step"])) for r in csv.DictReader(open(sys.argv[1]))]
want = list(range(40, 40 * len(steps) + 1, 40))
bad = [i for i, (a, b) in enumerate(zip(steps, want)) if a != b]
print("none" if not bad else "row %d has step %d, expected %d" % (bad[0], steps[bad[0]], want[bad[0]]))
PY
)
[ $rc = 130 ] && [ "$gap" = none ] && ok sigint-rows-gapless || bad "sigint-rows-gapless (exit $rc, $gap)" g.out g2.out

# 5. A changed experiment is refused on --resume; --force starts over.
"$bin" run exp.json --resume --set agent.options.lr=0.001 >c.out 2>c.err; rc=$?
[ $rc = 2 ] && grep -q "differs from the experiment" c.err && ok resume-changed || bad resume-changed c.err
"$bin" run exp.json --force --variant baseline --seeds 1 --set budget.env_steps=800 --set evaluation.every=0 >f.out 2>f.err; rc=$?
[ $rc = 0 ] && grep -q '"env_steps": 800' runs/cli_run/baseline/seed-0/summary.json && ok force || bad force f.out f.err

# 6. eval on a checkpoint, on its own scenario and on a parameter change.
"$bin" eval runs/cli_run/infobot/seed-0/checkpoints/latest.pt --episodes 8 >e.out 2>e.err && grep -q "return" e.out &&
  ok eval || bad eval e.out e.err
# The mode defaults to the run's evaluation.greedy (false in exp.json: sampling) and is printed.
grep -q "sampling actions (the run's evaluation.greedy" e.out && ok eval-mode-default || bad eval-mode-default e.out
"$bin" eval runs/cli_run/infobot/seed-0/checkpoints/latest.pt --episodes 8 --greedy >e5.out 2>e5.err &&
  grep -q "episodes, greedy$" e5.out && ok eval-mode-flag || bad eval-mode-flag e5.out e5.err
# From inside checkpoints/: the run folder is found from the checkpoint's absolute path.
(cd runs/cli_run/infobot/seed-0/checkpoints && "$bin" eval latest.pt --episodes 4 >../../../../../e6.out 2>../../../../../e6.err) &&
  grep -q "return" e6.out && ok eval-inside-checkpoints || bad eval-inside-checkpoints e6.out e6.err
"$bin" eval runs/cli_run/infobot/seed-0/checkpoints/latest.pt -p goal_side=left --episodes 8 >e2.out 2>e2.err &&
  grep -q '"goal_side":"left"' e2.out && ok eval-params || bad eval-params e2.out e2.err
"$bin" eval runs/cli_run/infobot/seed-0/checkpoints/latest.pt -p corridor_length=6 >e4.out 2>e4.err; rc=$?
[ $rc = 1 ] && grep -q "differ from the policy's" e4.err && ok eval-shape || bad eval-shape e4.err
"$bin" eval runs/nothing/checkpoints/latest.pt >e3.out 2>e3.err; rc=$?
[ $rc = 1 ] && grep -q "no checkpoint" e3.err && ok eval-missing || bad eval-missing e3.err

# 6b. heatmap: the decision-state maps of a trained tmaze agent; refusing to overwrite; not a grid.
"$bin" heatmap runs/cli_run/infobot/seed-0/checkpoints/latest.pt --episodes 20 >h.out 2>h.err &&
  grep -q "| junction |" h.out && [ -s runs/cli_run/infobot/seed-0/heatmap/kl.png ] &&
  [ -s runs/cli_run/infobot/seed-0/heatmap/episode0_visits.png ] &&
  head -1 runs/cli_run/infobot/seed-0/heatmap/cells.csv | grep -q "x,y,label,visits,mean_kl" &&
  grep -q "junction" runs/cli_run/infobot/seed-0/heatmap/by_label.md && ok heatmap || bad heatmap h.out h.err
"$bin" heatmap runs/cli_run/infobot/seed-0/checkpoints/latest.pt --episodes 5 >h2.out 2>h2.err; rc=$?
[ $rc = 2 ] && grep -q "already holds a heatmap" h2.err && ok heatmap-no-overwrite || bad heatmap-no-overwrite h2.err
"$bin" heatmap runs/cli_run/infobot/seed-0/checkpoints/latest.pt --episodes 5 --force --out hm2 >h3.out 2>h3.err &&
  [ -s hm2/visits.png ] && ok heatmap-out || bad heatmap-out h3.out h3.err

# 6c. render a trained policy: its own scenario by default, a clear error on other spaces.
"$bin" render --checkpoint runs/cli_run/infobot/seed-0/checkpoints/latest.pt --greedy --episodes 2 --no-png >rc.out 2>rc.err &&
  grep -q "checkpoint runs/cli_run/infobot/seed-0/checkpoints/latest.pt" rc.out &&
  [ -s runs/cli_run/infobot/seed-0/render/episode.gif ] && ok render-checkpoint || bad render-checkpoint rc.out rc.err
"$bin" render --checkpoint runs/cli_run/infobot/seed-0/checkpoints/latest.pt -p corridor_length=6 --out rc2 >rc2.out 2>rc2.err; rc=$?
[ $rc = 1 ] && grep -q "differ from the policy's" rc2.err && ok render-checkpoint-shape || bad render-checkpoint-shape rc2.err

# 7. Faults: an unwritable output folder, a report of nothing, a bad variant name.
"$bin" run exp.json --out /proc/infobot >u.out 2>u.err; rc=$?
[ $rc = 1 ] && [ "$(wc -l <u.err)" = 1 ] && grep -q "cannot create the run folder" u.err && ok unwritable || bad unwritable u.err
"$bin" report "$tmp/none" >n.out 2>n.err; rc=$?
[ $rc = 1 ] && grep -q "no experiment folder" n.err && ok report-missing || bad report-missing n.err
"$bin" run exp.json --variant basline >v.out 2>v.err; rc=$?
[ $rc = 2 ] && grep -q 'did you mean "baseline"' v.err && ok variant-typo || bad variant-typo v.err

# 8. Paths reach child processes (the plot script) as arguments, never through a shell: quotes,
#    $( ), backquotes and ; in the output folder and in `report`'s folder are only characters.
cat >tiny.json <<'JSON'
{"name": "tiny", "scenario": {"name": "gridworld/tmaze"}, "budget": {"env_steps": 800, "num_envs": 4},
 "agent": {"network": {"actor_hidden": [8], "critic_hidden": [8]}}, "evaluation": {"episodes": 4}, "seeds": 1}
JSON
weird='o'"'"'$(touch PWNED1)'"'"'`touch PWNED2`; touch PWNED3 "x'
"$bin" run tiny.json --out "$weird" >w.out 2>w.err; rc=$?
"$bin" report "$weird/tiny" >w2.out 2>w2.err; rc2=$?
if [ $rc = 0 ] && [ $rc2 = 0 ] && [ -s "$weird/tiny/report.md" ] && ! ls PWNED* "$weird"/PWNED* >/dev/null 2>&1; then
  ok shell-metacharacters
else
  bad "shell-metacharacters (rc $rc, $rc2; $(ls -d PWNED* 2>/dev/null))" w.out w.err w2.err
fi
if $py -c "import matplotlib" 2>/dev/null; then
  [ -s "$weird/tiny/plots/return.png" ] && ok plots-weird-path || bad plots-weird-path w.out
fi

# 9. Write failures and killed jobs. A file size limit makes every checkpoint write fail (EFBIG, as
#    a full disk's ENOSPC): the job reports the reason in its log and summary, leaves no
#    temporary file, and the launcher prints the reason.
(ulimit -f 8; "$bin" run tiny.json --out full >f.out 2>f.err); rc=$?
fsum=full/tiny/default/seed-0/summary.json
[ -f $fsum ] || fsum=$(ls full/tiny/*/seed-0/summary.json 2>/dev/null | head -1)
if [ $rc = 1 ] && grep -q "File too large" f.err && grep -q '"failed"' "$fsum" && grep -q "File too large" "$fsum" &&
   ! ls full/tiny/*/seed-0/checkpoints/*.tmp >/dev/null 2>&1; then
  ok write-failure
else
  bad "write-failure (exit $rc)" f.out f.err "$fsum"
fi
#    A job killed by a signal is reported with the signal's name, and its summary says so.
"$bin" run tiny.json --out sig --set budget.env_steps=4000000 >g.out 2>g.err &
pid=$!
child=""
for _ in $(seq 1 300); do
  child=$(pgrep -f "infobot train sig/" | head -1)
  [ -n "$child" ] && [ -n "$(ls sig/tiny/*/seed-0/metrics.csv 2>/dev/null)" ] && break
  sleep 0.05
done
# A second trainer on the live run is refused, and leaves the live run's summary alone.
sdir=$(dirname "$(ls sig/tiny/*/seed-0/metrics.csv 2>/dev/null | head -1)")
"$bin" train "$sdir" >t2.out 2>t2.err; rc2=$?
[ $rc2 = 1 ] && grep -q "being trained by another process" t2.err && grep -q '"running"' "$sdir/summary.json" &&
  ok second-trainer-refused || bad "second-trainer-refused (exit $rc2)" t2.err "$sdir/summary.json"
[ -n "$child" ] && kill -9 "$child"
wait $pid; rc=$?
gsum=$(ls sig/tiny/*/seed-0/summary.json 2>/dev/null | head -1)
if [ $rc = 1 ] && grep -q "killed by signal SIGKILL" g.err && grep -q "killed by signal SIGKILL" "$gsum"; then
  ok killed-job-named
else
  bad "killed-job-named (exit $rc, child $child)" g.out g.err "$gsum"
fi

if [ $fail = 0 ]; then echo "run: all passed"; fi
exit $fail
