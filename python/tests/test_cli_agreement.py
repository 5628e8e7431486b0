"""The Python package and the `quadgait` binary give the same numbers for the same trial."""

import json
import os
import subprocess

import pytest

import quadgait


def test_run_trial_equals_quadgait_run_bit_for_bit():
    binary = os.environ.get("QUADGAIT_BIN")
    if not binary:
        pytest.skip("set QUADGAIT_BIN to the quadgait binary (scripts/test does) to compare with the CLI")
    for args in [dict(gait="trot", speed=1.0, terrain="flat", seed=2), dict(gait="trot-run", speed=1.6, terrain="slope:12", seed=9)]:
        out = subprocess.run([binary, "run", "--gait", args["gait"], "--speed", str(args["speed"]), "--terrain", args["terrain"], "--seed", str(args["seed"]), "--duration", "1.5", "--json"],
                             check=True, capture_output=True, text=True)
        cli = json.loads(out.stdout)
        py = quadgait.run_trial(duration=1.5, **args)
        for field in ["success", "distance", "mean_speed", "cot", "stb", "energy", "final_position", "mpc_solves", "sim_time"]:
            assert py.summary[field] == cli[field], (args, field)
