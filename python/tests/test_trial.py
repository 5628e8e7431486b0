"""Trials from Python: the summary, the time series as numpy arrays, and a recording read back with the
Python mcap package."""

import json
import pathlib

import numpy as np
import pytest

import quadgait

URDF = pathlib.Path(__file__).resolve().parents[2] / "models" / "go2" / "go2.urdf"


@pytest.fixture(scope="module")
def trot():
    return quadgait.run_trial(gait="trot", speed=1.0, terrain="flat", duration=2.0, seed=3)


def test_a_trot_gives_arrays_of_the_documented_shapes_consistent_with_its_summary(trot):
    assert trot.success and trot.fall_reason is None
    ts = trot.timeseries
    t = len(ts["time"])
    # Every 1 ms control tick of the whole trial.
    assert t == round(trot.sim_time / 0.001)
    expected = {"time": (t,), "base_position": (t, 3), "base_orientation": (t, 4), "base_linear_velocity": (t, 3), "base_angular_velocity": (t, 3),
                "rpy": (t, 3), "forward_speed": (t,), "q": (t, 12), "qd": (t, 12), "tau": (t, 12), "foot_height": (t, 4), "contact": (t, 4),
                "scheduled_stance": (t, 4), "foot_force": (t, 4), "gait_id": (t,), "transition": (t,), "stb": (t,)}
    assert {k: v.shape for k, v in ts.items()} == expected
    for k, v in ts.items():
        if v.dtype.kind == "f":
            assert np.isfinite(v).all(), k
    assert ts["contact"].dtype == bool and ts["gait_id"].dtype == np.uint8
    assert np.all(np.diff(ts["time"]) > 0)
    assert ts["time"][-1] == pytest.approx(trot.sim_time)
    np.testing.assert_allclose(ts["base_position"][-1], trot.final_position)
    # The window's mean speed and STB from the arrays agree with the summary.
    window = ts["time"] > trot.sim_time - 2.0
    assert ts["forward_speed"][window].mean() == pytest.approx(trot.mean_speed, rel=0.02)
    assert ts["stb"][window].mean() == pytest.approx(trot.stb, rel=0.02)
    # Trot: diagonal pairs in stance together, all of it in gait 1 (trot) after the stand.
    assert set(ts["gait_id"][window]) == {1}
    stance = ts["scheduled_stance"][window]
    np.testing.assert_array_equal(stance[:, 0], stance[:, 3])
    np.testing.assert_array_equal(stance[:, 1], stance[:, 2])
    assert (np.abs(ts["tau"]) <= quadgait.Sim().effort_limits + 1e-9).all()


def test_the_same_arguments_repeat_bit_for_bit_and_sample_hz_samples(trot):
    again = quadgait.run_trial(gait="trot", speed=1.0, terrain="flat", duration=2.0, seed=3, sample_hz=100)
    assert again.cot == trot.cot and again.distance == trot.distance
    t = again.timeseries["time"]
    assert len(t) == pytest.approx(trot.sim_time * 100, abs=1)
    np.testing.assert_array_equal(again.timeseries["q"][-1], trot.timeseries["q"][-1])


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match="gait: 'gallop'"):
        quadgait.run_trial(gait="gallop")
    with pytest.raises(ValueError, match="terrain"):
        quadgait.run_trial(terrain="moon")
    with pytest.raises(ValueError, match="sample_hz"):
        quadgait.run_trial(sample_hz=0.0)
    with pytest.raises(ValueError, match="seed"):
        quadgait.run_trial(seed=-1)
    with pytest.raises(ValueError, match="duration"):
        quadgait.run_trial(duration=float("nan"))


def test_a_recording_reads_back_with_the_python_mcap_package(tmp_path):
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    path = tmp_path / "trot.mcap"
    r = quadgait.run_trial(gait="trot", speed=0.8, duration=1.0, record=path)
    with pytest.raises(FileExistsError):
        quadgait.run_trial(duration=1.0, record=path)

    with open(path, "rb") as f:
        reader = make_reader(f)
        protobuf = DecoderFactory()
        summary = reader.get_summary()
        assert summary is not None and summary.chunk_indexes
        assert all(c.compression == "zstd" for c in summary.chunk_indexes)
        channels = {c.topic: (c.message_encoding, summary.schemas[c.schema_id].name if c.schema_id else "") for c in summary.channels.values()}
        assert channels["/tf"] == ("protobuf", "foxglove.FrameTransforms")
        assert channels["/terrain"][1] == channels["/contact_forces"][1] == "foxglove.SceneUpdate"
        assert channels["/events"][1] == "foxglove.Log"
        for t in ["/joint_states", "/base", "/feet", "/gait", "/mpc", "/metrics", "/summary"]:
            assert channels[t][0] == "json", t

        counts, last_time, last = {}, {}, {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            topic = channel.topic
            decoded = protobuf.decoder_for(channel.message_encoding, schema)(message.data) if channel.message_encoding == "protobuf" else json.loads(message.data)
            counts[topic] = counts.get(topic, 0) + 1
            assert message.log_time >= last_time.get(topic, 0), f"{topic}: times go backwards"
            last_time[topic] = message.log_time
            last[topic] = decoded

    samples = round(r.sim_time * 100)
    for t in ["/tf", "/joint_states", "/base", "/feet", "/gait", "/metrics", "/contact_forces"]:
        assert abs(counts[t] - samples) <= 1, (t, counts[t], samples)
    assert counts["/terrain"] == 1 and counts["/summary"] == 1
    assert counts["/mpc"] == r.mpc_solves

    links = URDF.read_text().count("<link name=")
    tf = last["/tf"].transforms
    assert len(tf) == links
    assert (tf[0].parent_frame_id, tf[0].child_frame_id) == ("world", "base")
    end = tf[0].translation
    assert [end.x, end.y, end.z] == pytest.approx(r.final_position, abs=1e-9)
    assert last["/summary"]["distance"] == r.distance
    assert last["/summary"]["settings"] == r.settings, "the recording holds the settings the trial ran with"
    assert last["/base"]["position"] == pytest.approx(r.final_position, abs=1e-12)
    assert last["/joint_states"]["name"][0] == "FR_hip_joint"


def test_every_error_is_a_quadgait_error_and_keeps_its_builtin_class(tmp_path):
    with pytest.raises(quadgait.ConfigError, match="terrain: unknown terrain 'moon'") as bad:
        quadgait.run_trial(terrain="moon")
    assert isinstance(bad.value, quadgait.Error) and isinstance(bad.value, ValueError)
    with pytest.raises(quadgait.ConfigError, match=r"speed: 9 m/s is outside \[0, 5\]"):
        quadgait.run_trial(speed=9.0, duration=1.0)
    with pytest.raises(quadgait.FileNotFound, match="no-such-map.json") as missing:
        quadgait.GaitMap.load(tmp_path / "no-such-map.json")
    assert isinstance(missing.value, quadgait.FileError) and isinstance(missing.value, FileNotFoundError)
    assert issubclass(quadgait.FileExists, FileExistsError) and issubclass(quadgait.FileError, OSError)
    assert issubclass(quadgait.SimulationError, RuntimeError) and issubclass(quadgait.SimulationError, quadgait.Error)
    assert quadgait.Error.__module__ == "quadgait"


def test_the_world_is_a_choice_recorded_in_the_summary(trot):
    # The default is the Go2's motors; the ideal world is the other choice, and they differ.
    assert trot.actuators == "go2"
    ideal = quadgait.run_trial(gait="trot", speed=1.0, terrain="flat", duration=2.0, seed=3, actuators="ideal")
    assert ideal.actuators == "ideal" and ideal.success
    assert ideal.cot != trot.cot
    # Both report the electrical CoT beside the paper's; the motors draw at least the work they deliver.
    for r in (trot, ideal):
        assert r.cot_electrical >= r.cot > 0
        m = r.motors
        assert m["copper_energy"] > 0 and m["electrical_energy"] >= r.energy
        assert len(m["joint_speed_peak"]) == 12 and all(p >= q for p, q in zip(m["joint_speed_peak"], m["joint_speed_p99"]))
    # Only the go2 world has joint friction.
    assert trot.motors["friction_energy"] > 0 and ideal.motors["friction_energy"] == 0
    with pytest.raises(quadgait.ConfigError, match="actuators"):
        quadgait.run_trial(duration=1.0, actuators="real")


def test_settings_from_keywords_and_a_file_lay_over_rusts_defaults(tmp_path):
    base = quadgait.run_trial(gait="trot", speed=0.8, duration=0.5, seed=1)
    lowered = quadgait.run_trial(gait="trot", speed=0.8, duration=0.5, seed=1, controller={"body_height": 0.30, "swing": {"apex_height": 0.07}})
    settings = lowered.settings
    assert settings["controller"]["body_height"] == 0.30 and settings["controller"]["swing"]["apex_height"] == 0.07
    # What the keywords leave out keeps Rust's defaults (not copied into Python).
    assert settings["controller"]["swing"]["laws"] == base.settings["controller"]["swing"]["laws"]
    assert settings["sensors"] == base.settings["sensors"]
    assert lowered.energy != base.energy
    file = tmp_path / "s.toml"
    file.write_text("[controller]\nbody_height = 0.30\nmu = 0.5\n")
    both = quadgait.run_trial(gait="trot", speed=0.8, duration=0.5, seed=1, config=file, controller={"mu": 0.45})
    assert (both.settings["controller"]["body_height"], both.settings["controller"]["mu"]) == (0.30, 0.45)


def test_a_bad_setting_raises_naming_its_section_and_field(tmp_path):
    with pytest.raises(quadgait.ConfigError, match=r"keyword arguments: \[controller\]: unknown field `mew`"):
        quadgait.run_trial(duration=0.5, controller={"mew": 0.5})
    with pytest.raises(quadgait.ConfigError, match=r"controller.mu: -1"):
        quadgait.run_trial(duration=0.5, controller={"mu": -1.0})
    with pytest.raises(quadgait.ConfigError, match="sensors: a dict"):
        quadgait.run_trial(duration=0.5, sensors=250)
    bad = tmp_path / "bad.toml"
    bad.write_text("[sensors]\nimu_rat = 250\n")
    with pytest.raises(quadgait.ConfigError, match=r"bad.toml:2: \[sensors\]: unknown field `imu_rat`"):
        quadgait.run_trial(duration=0.5, config=bad)


def test_a_trial_on_mujoco_names_its_engine_and_friction_and_the_time_series_is_the_engine_s():
    rapier = quadgait.run_trial(gait="trot", speed=1.0, duration=1.0, seed=2)
    mujoco = quadgait.run_trial(gait="trot", speed=1.0, duration=1.0, seed=2, engine="mujoco")
    assert (rapier.engine, rapier.friction) == ("rapier", 0.8)
    assert (mujoco.engine, mujoco.friction, mujoco.success) == ("mujoco", 0.4, True)
    assert mujoco.settings["engine"] == "mujoco" and mujoco.settings["plant"]["dt"] == 0.002
    # MuJoCo steps 2 ms: half the samples of Rapier's 1 ms over the same simulated time.
    assert abs(len(mujoco.timeseries["time"]) * 2 - len(rapier.timeseries["time"])) <= 2
    assert mujoco.cot != rapier.cot
    grippy = quadgait.run_trial(gait="trot", speed=1.0, duration=1.0, seed=2, engine="mujoco", friction=0.8)
    assert grippy.friction == 0.8 and grippy.cot != mujoco.cot
    with pytest.raises(quadgait.ConfigError, match="engine"):
        quadgait.run_trial(duration=0.5, engine="bullet")
    with pytest.raises(quadgait.ConfigError, match="friction"):
        quadgait.run_trial(duration=0.5, friction="high")
