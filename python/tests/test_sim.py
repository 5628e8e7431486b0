"""The bare simulator: what a user bringing their own controller relies on."""

import numpy as np
import pytest

import quadgait


def test_names_and_the_state_layout():
    sim = quadgait.Sim()
    assert sim.joint_names[:3] == ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"] and len(sim.joint_names) == 12
    assert sim.foot_names == ["FR", "FL", "RR", "RL"]
    s = sim.state()
    shapes = {k: np.shape(v) for k, v in s.items()}
    assert shapes == {
        "time": (), "base_position": (3,), "base_orientation": (4,), "base_linear_velocity": (3,), "base_angular_velocity": (3,),
        "q": (12,), "qd": (12,), "tau": (12,), "foot_position": (4, 3), "foot_contact": (4,), "foot_force": (4,), "foot_normal": (4, 3),
    }
    np.testing.assert_allclose(s["q"], sim.home_pose)
    # Spawned standing: the feet are on the ground.
    assert np.all(np.abs(s["foot_position"][:, 2] - 0.022) < 1e-3)
    # The Go2 of models/go2 (as `quadgait stand`'s total_mass).
    assert sim.mass == pytest.approx(16.087, abs=1e-6)


def pd(sim, target, kp=100.0, kd=2.0):
    s = sim.state()
    return kp * (target - s["q"]) - kd * s["qd"]


def test_zero_torque_falls_and_a_pd_stand_holds():
    limp = quadgait.Sim()
    for _ in range(2000):
        limp.step(np.zeros(12))
    assert limp.state()["base_position"][2] < 0.15, "without torques the robot collapses"

    sim = quadgait.Sim(terrain="slope:12")
    for _ in range(3000):
        sim.step(pd(sim, sim.home_pose))
    s = sim.state()
    assert abs(sim.time - 3.0) < 1e-9
    assert s["base_position"][2] - sim.ground_height(*s["base_position"][:2]) > 0.25, "the PD stand holds on the slope"
    assert s["foot_contact"].all()
    assert abs(s["foot_force"].sum() - sim.mass * 9.81 * np.cos(np.radians(12))) < 0.05 * sim.mass * 9.81


def test_torques_beyond_the_limits_are_clamped_and_reported():
    tau = np.zeros(12)
    tau[2] = 1000.0
    # Ideal actuators: clamped to the effort limit in the step it is given.
    ideal = quadgait.Sim(actuators="ideal")
    clamped = ideal.step(tau)
    assert clamped.dtype == bool and clamped.tolist() == [i == 2 for i in range(12)]
    assert ideal.state()["tau"][2] == ideal.effort_limits[2]
    # The Go2's motors (the default): the command acts 2 ms (two steps) later, at the peak torque
    # while the knee is slow.
    go2 = quadgait.Sim()
    assert not go2.step(tau).any() and not go2.step(tau).any()
    assert go2.step(tau).tolist() == [i == 2 for i in range(12)]
    assert go2.state()["tau"][2] == go2.effort_limits[2]
    with pytest.raises(quadgait.ConfigError, match="actuators"):
        quadgait.Sim(actuators="real")


def test_reset_places_the_robot_and_the_same_steps_repeat_bit_for_bit():
    sim = quadgait.Sim()
    sim.reset(base_pose=[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
    assert sim.time == 0.0 and abs(sim.state()["base_position"][2] - 1.0) < 1e-12
    runs = []
    for _ in range(2):
        sim.reset()
        for k in range(500):
            sim.step(pd(sim, sim.home_pose + 0.2 * np.sin(0.01 * k)))
        runs.append(sim.state())
    for key in runs[0]:
        np.testing.assert_array_equal(runs[0][key], runs[1][key])


def test_bad_input_raises_value_error_naming_the_argument(tmp_path):
    sim = quadgait.Sim()
    with pytest.raises(ValueError, match="tau: 3 values given, 12 needed"):
        sim.step([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="not a finite number"):
        sim.step([float("nan")] + [0.0] * 11)
    with pytest.raises(ValueError, match="base_pose"):
        sim.reset(base_pose=[0.0, 0.0])
    with pytest.raises(ValueError, match="terrain"):
        quadgait.Sim(terrain="lava")
    with pytest.raises(ValueError, match="dt"):
        quadgait.Sim(dt=-1.0)
    with pytest.raises(FileNotFoundError, match="missing.urdf"):
        quadgait.Sim(urdf=str(tmp_path / "missing.urdf"))
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(ValueError, match="broken.urdf"):
        quadgait.Sim(urdf=str(broken))


def test_the_solver_settings_default_to_the_simulators_and_are_checked():
    def stand(**settings):
        sim = quadgait.Sim(**settings)
        for k in range(300):
            sim.step(pd(sim, sim.home_pose + 0.2 * np.sin(0.02 * k)))
        return sim.state()["q"]

    np.testing.assert_array_equal(stand(), stand(substeps=2, pgs_iterations=3))
    coarse = stand(substeps=1, pgs_iterations=1)
    assert not np.array_equal(coarse, stand()), "the setting reaches the solver"
    np.testing.assert_allclose(coarse, stand(), atol=0.05)  # the same motion, solved more loosely
    with pytest.raises(ValueError, match="substeps"):
        quadgait.Sim(substeps=0)
    with pytest.raises(ValueError, match="pgs_iterations"):
        quadgait.Sim(pgs_iterations=101)


def test_the_driver_law_holds_a_stand_from_targets_and_gains():
    # As Unitree's LowCmd: no torque, only q targets and gains; the motors' drivers do the PD each step.
    sim = quadgait.Sim(terrain="slope:12")
    for _ in range(2000):
        sim.step(np.zeros(12), q=sim.home_pose, kp=np.full(12, 60.0), kd=np.full(12, 5.0))
    s = sim.state()
    assert s["base_position"][2] > 0.2 and np.all(np.abs(s["qd"]) < 0.05)
    # At rest the torque is the driver's law: the knees sag until kp (q* − q) carries the load.
    # (within the joints' Coulomb friction, 0.2 N·m, which carries part of a load at rest).
    np.testing.assert_allclose(s["tau"], 60.0 * (sim.home_pose - s["q"]) - 5.0 * s["qd"], atol=0.2)
    assert np.max(np.abs(s["tau"])) > 5.0
    with pytest.raises(quadgait.Error, match="kd"):
        sim.step(np.zeros(12), kd=np.full(12, -1.0))
    with pytest.raises(ValueError, match="kp"):
        sim.step(np.zeros(12), kp=[1.0, 2.0])
