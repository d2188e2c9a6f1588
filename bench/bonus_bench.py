#!/usr/bin/env python3
"""bench/bonus_bench.py [--rounds 3] [--checkpoint PATH] — what each exploration bonus costs A2C.

Runs build/infobot_bench_train on MultiRoom N3-S4 (16 envs x 5 steps, the paper's network)
without a bonus and with each bonus (agents/explore/), in interleaved rounds: each round runs
every configuration once, so that the machine's drift touches all of them alike. Prints
bench/results/bonus.csv's rows: env-steps/s (min-max over rounds) and the rate as a fraction of the
same round's run without a bonus (min-max). The infobot rows read an encoder checkpoint on the same
observations (default: the one scenarios/presets/multiroom_generalisation.json trains).
"""
import argparse
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SCENARIO = ["gridworld/multiroom"]
PARAMS = '{"num_rooms": 3, "max_room_size": 4}'


def configs(checkpoint):
    # (label, bonus JSON or None, updates): updates sized to a few seconds per run
    return [
        ("none", None, 8000),
        ("count (exact)", '{"type": "count"}', 4000),
        ("count (simhash, 32 bits)", '{"type": "count", "key": "simhash"}', 4000),
        ("infobot", '{"type": "infobot", "checkpoint": "%s"}' % checkpoint, 2000),
        ("infobot (counts false)", '{"type": "infobot", "checkpoint": "%s", "counts": false}' % checkpoint, 2000),
        ("icm", '{"type": "icm"}', 600),
        ("rnd", '{"type": "rnd"}', 600),
        ("vime", '{"type": "vime"}', 600),
    ]


def run(bonus, updates):
    cmd = [os.path.join(ROOT, "build", "infobot_bench_train")]
    if bonus:
        cmd += ["--bonus", bonus]
    cmd += SCENARIO + [str(updates), PARAMS]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT).stdout
    return float(re.search(r"([0-9.]+) env-steps/s", out).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--checkpoint", default="runs/multiroom_generalisation/infobot/seed-0/checkpoints/latest.pt")
    ap.add_argument("--commit", default="")
    ap.add_argument("--machine", default="")
    a = ap.parse_args()
    cs = configs(a.checkpoint)
    rates = {c[0]: [] for c in cs}
    for r in range(a.rounds):
        for label, bonus, updates in cs:
            rates[label].append(run(bonus, updates))
            print("round %d %-26s %9.0f env-steps/s" % (r + 1, label, rates[label][-1]), file=sys.stderr)
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["bonus", "env_steps_per_s_min", "env_steps_per_s_max", "of_no_bonus_min", "of_no_bonus_max", "command",
                "commit", "machine", "note"])
    for label, bonus, updates in cs:
        x = rates[label]
        ratio = [x[i] / rates["none"][i] for i in range(a.rounds)]
        cmd = "build/infobot_bench_train %s%s %d '%s'" % ("--bonus '%s' " % bonus if bonus else "", SCENARIO[0], updates, PARAMS)
        w.writerow([label, "%.0f" % min(x), "%.0f" % max(x), "%.3f" % min(ratio), "%.3f" % max(ratio), cmd, a.commit,
                    a.machine, "%d interleaved rounds (python3 bench/bonus_bench.py)" % a.rounds])


if __name__ == "__main__":
    main()
