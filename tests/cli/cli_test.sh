#!/usr/bin/env bash
# tests/cli/cli_test.sh BIN SOURCE_DIR — the command line through the real binary: exit codes and
# one-line messages.
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME EXPECTED_STATUS PATTERN -- command...
  local name=$1 want=$2 pattern=$3
  shift 4
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; cat "$tmp/out" "$tmp/err"; fail=1; return
  fi
  if ! grep -q -- "$pattern" "$tmp/out" "$tmp/err"; then
    echo "FAIL $name: output lacks '$pattern'"; cat "$tmp/out" "$tmp/err"; fail=1; return
  fi
  if [ "$want" = 2 ] && [ "$(wc -l <"$tmp/err")" != 1 ]; then
    echo "FAIL $name: a config error must be one line on stderr"; cat "$tmp/err"; fail=1; return
  fi
  echo "ok   $name"
}

check list 0 "gridworld/tmaze" -- "$bin" list
check list-table 0 "corridor_length" -- "$bin" list
check list-int-range 0 "\[1, 100000\]" -- "$bin" list
for preset in "$src"/scenarios/presets/*.json; do
  name=$(basename "$preset" .json)
  check "validate-$name" 0 "ok" -- "$bin" validate "$preset"
  # The printed config is itself a valid experiment file that resolves to the same plan.
  "$bin" validate "$preset" >"$tmp/$name.resolved.json" 2>/dev/null
  "$bin" validate "$tmp/$name.resolved.json" >"$tmp/$name.again.json" 2>"$tmp/$name.again.err"
  if cmp -s "$tmp/$name.resolved.json" "$tmp/$name.again.json"; then
    echo "ok   validate-output-$name"
  else
    echo "FAIL validate-output-$name"; cat "$tmp/$name.again.err"; fail=1
  fi
done
echo '{"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"num_agents": "three"}}}' >"$tmp/bad.json"
check validate-bad 2 "bad.json:/scenario/params/num_agents: unknown key" -- "$bin" validate "$tmp/bad.json"
printf '{\n "name": "x",\n' >"$tmp/trunc.json"
check validate-malformed 2 "invalid JSON at line" -- "$bin" validate "$tmp/trunc.json"
check validate-missing 2 "cannot open the file" -- "$bin" validate "$tmp/none.json"
check no-command 2 "error" -- "$bin"
check unknown-option 2 "error" -- "$bin" run "$tmp/bad.json" --bogus
check help 0 "Usage" -- "$bin" run --help
echo '{"name": "tiny", "scenario": {"name": "gridworld/tmaze"}, "budget": {"env_steps": 400, "num_envs": 4}, "seeds": 2}' >"$tmp/tiny.json"
check run-random 0 "default/seed-1 *complete" -- "$bin" run "$tmp/tiny.json" --out "$tmp/runs"
check run-random-report 0 "| return |" -- cat "$tmp/runs/tiny/report.md"
check render 0 "episode.gif (9 frames, random policy)" -- "$bin" render particles/mordatch --max-frames 9 --out "$tmp/r"
if [ "$(head -c 6 "$tmp/r/episode.gif" 2>/dev/null)" != "GIF89a" ] || [ ! -s "$tmp/r/frame_008.png" ]; then
  echo "FAIL render-files: no GIF89a or no 9th frame"; fail=1; else echo "ok   render-files"; fi
check render-no-overwrite 2 "already holds a render" -- "$bin" render particles/mordatch --out "$tmp/r"
check render-force 0 "episode.gif" -- "$bin" render particles/reference --no-png --force --out "$tmp/r"
# --force with fewer frames: the earlier render's frames are gone, only the new ones remain.
check render-force-fewer 0 "episode.gif (4 frames" -- "$bin" render particles/mordatch --max-frames 4 --force --out "$tmp/r"
if [ "$(ls "$tmp/r"/frame_*.png | wc -l)" = 4 ]; then echo "ok   render-force-stale-frames"; else
  echo "FAIL render-force-stale-frames: $(ls "$tmp/r")"; fail=1; fi
# A render that cannot be written (a file size limit, as a full disk) leaves no episode.gif.tmp.
(ulimit -f 4; "$bin" render particles/mordatch --max-frames 200 --no-png --out "$tmp/rf" >"$tmp/rf.out" 2>&1)
if [ ! -e "$tmp/rf/episode.gif.tmp" ] && [ ! -e "$tmp/rf/episode.gif" ]; then echo "ok   render-write-failure"; else
  echo "FAIL render-write-failure: $(ls "$tmp/rf")"; cat "$tmp/rf.out"; fail=1; fi
for grid in tmaze multiroom findobj pacman ascii; do
  check "render-$grid" 0 "episode.gif (6 frames, random policy)" -- "$bin" render gridworld/$grid --max-frames 6 --no-png --out "$tmp/g-$grid"
done
check render-ascii-map 0 "episode.gif" -- "$bin" render gridworld/ascii -p 'map=#####|#>.G#|#####' --no-png --out "$tmp/g-map"
check render-ascii-bad-map 2 "unknown cell '?' at row 1, column 2" -- "$bin" render gridworld/ascii -p 'map=#####|#>?G#|#####' --out "$tmp/g-bad"
check render-bad-param 2 "/scenario/params/num_agents: expected an integer in \[2, 6\]" -- "$bin" render particles/mordatch -p num_agents=9 --out "$tmp/b"
check render-negative-seed 2 "Value -1 not in range 0 to 9223372036854775807" -- "$bin" render particles/mordatch --seed -1 --out "$tmp/b"
check render-param-form 2 "expected name=value" -- "$bin" render particles/mordatch -p num_agents --out "$tmp/b"
if [ $fail = 0 ]; then echo "cli: all passed"; fi
exit $fail
