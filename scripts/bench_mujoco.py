#!/usr/bin/env python3
"""MuJoCo beside quadgait: physics steps per second of the Go2 under the same joint-PD stand.

MuJoCo (the `mujoco` Python package) runs the Go2 of ../shared/go2/mujoco_menagerie/go2.xml (its mesh
visuals dropped: the menagerie's mesh files are not shipped there; collisions are primitives anyway) on a
plane at dt = 1 ms, from its "home" keyframe, under τ = Kp (q_home − q) − Kd q̇ with Kp = 100, Kd = 2 as
`quadgait bench sim` uses. Two MuJoCo figures: the PD computed in Python each step (what a Python user
gets) and the engine alone (the same loop with the PD's own time, measured separately, taken out). quadgait's figure is
`quadgait bench sim --json` (the PD in Rust each step, one thread). The script prints all three and the
ratios, medians of 7 repeats of 5000 steps.

Usage: python scripts/bench_mujoco.py [--quadgait target/release/quadgait] [--json]
Skips (exit 0, with a message) where ../shared or mujoco is absent.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
KP, KD, DT, STEPS, REPEATS = 100.0, 2.0, 0.001, 5000, 7


def skip(reason):
    print(f"skipped: {reason}")
    sys.exit(0)


def go2_without_meshes(path):
    """The menagerie Go2 as XML text: mesh assets and mesh geoms removed, a floor added, dt set."""
    tree = ET.parse(path)
    root = tree.getroot()
    for parent in root.iter():
        for child in list(parent):
            if child.tag == "mesh" or (child.tag == "geom" and "mesh" in child.attrib):
                parent.remove(child)
    root.find("compiler").attrib.pop("meshdir", None)
    option = root.find("option")
    if option is None:
        option = ET.SubElement(root, "option")
    option.set("timestep", str(DT))
    world = root.find("worldbody")
    ET.SubElement(world, "geom", {"name": "floor", "type": "plane", "size": "0 0 0.05"})
    return ET.tostring(root, encoding="unicode")


def mujoco_rates(mujoco, np, xml):
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    key = model.key("home").id
    # Actuators are ordered FR FL RR RL, joints in qpos FL FR RL RR: index through each motor's joint.
    joints = model.actuator_trnid[:, 0]
    qadr = model.jnt_qposadr[joints]
    dadr = model.jnt_dofadr[joints]
    home = model.key_qpos[key][qadr].copy()

    def pd_ctrl():
        data.ctrl[:] = KP * (home - data.qpos[qadr]) - KD * data.qvel[dadr]

    def reset():
        mujoco.mj_resetDataKeyframe(model, data, key)
        for _ in range(1000):  # settle into the stand, as quadgait's bench does
            pd_ctrl()
            mujoco.mj_step(model, data)

    def with_pd():
        """(steps/s with the PD, steps/s of the engine alone: the PD's own time taken out)."""
        t0 = time.perf_counter()
        for _ in range(STEPS):
            pd_ctrl()
            mujoco.mj_step(model, data)
        total = time.perf_counter() - t0
        t1 = time.perf_counter()
        for _ in range(STEPS):
            pd_ctrl()
        pd_only = time.perf_counter() - t1
        return STEPS / total, STEPS / (total - pd_only)

    reset()
    rates = [with_pd() for _ in range(REPEATS)]
    pd = statistics.median(r[0] for r in rates)
    engine = statistics.median(r[1] for r in rates)
    height = float(data.qpos[2])  # after the PD stand: the robot is up
    return pd, engine, height


def quadgait_rate(binary):
    out = subprocess.run([binary, "bench", "sim", "--json", "--steps", str(STEPS), "--repeats", str(REPEATS)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["steps_per_s"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quadgait", default=os.environ.get("QUADGAIT_BIN", str(ROOT / "target/release/quadgait")))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    shared = Path(os.environ.get("QUADGAIT_SHARED", ROOT.parent / "shared"))
    xml_path = shared / "go2/mujoco_menagerie/go2.xml"
    if not xml_path.exists():
        skip(f"{xml_path} is absent (set QUADGAIT_SHARED)")
    try:
        import mujoco
        import numpy as np
    except ImportError as e:
        skip(f"the mujoco package is not installed ({e}); pip install mujoco")
    if not Path(args.quadgait).exists():
        skip(f"{args.quadgait} is absent: cargo build --release (or --quadgait PATH)")
    pd, engine, height = mujoco_rates(mujoco, np, go2_without_meshes(xml_path))
    ours = quadgait_rate(args.quadgait)
    result = {
        "mujoco_version": mujoco.__version__,
        "dt": DT,
        "mujoco_pd_in_python_steps_per_s": pd,
        "mujoco_engine_only_steps_per_s": engine,
        "mujoco_stand_height": height,
        "quadgait_steps_per_s": ours,
        "ratio_quadgait_over_mujoco_pd": ours / pd,
        "ratio_quadgait_over_mujoco_engine": ours / engine,
    }
    if args.json:
        print(json.dumps(result))
        return
    print(f"MuJoCo {result['mujoco_version']}, Go2 (menagerie), joint-PD stand at dt = {DT} s, medians of {REPEATS} × {STEPS} steps, one thread:")
    print(f"  MuJoCo, PD in Python each step  {pd:10.0f} steps/s  (stand height {height:.3f} m)")
    print(f"  MuJoCo, engine only             {engine:10.0f} steps/s")
    print(f"  quadgait (Rapier), PD in Rust   {ours:10.0f} steps/s")
    print(f"  quadgait / MuJoCo: {ours / pd:.2f} against the Python-PD loop, {ours / engine:.2f} against the engine alone")


if __name__ == "__main__":
    main()
