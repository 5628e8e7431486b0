"""Sweeps as DataFrames (threads, a results folder, a Dask cluster on 127.0.0.1), maps and the strategy."""

import json

import pytest

import quadgait

SMALL = dict(speeds=[0.5, 1.2], gaits=["trot", "trot-run"], terrains=["flat", "slope:12"], reps=1, duration=1.0, seed=5)


def comparable(df):
    return df.drop(columns=["wall_time"]).reset_index(drop=True)


@pytest.fixture(scope="module")
def local():
    return quadgait.sweep(**SMALL, jobs=1)


def test_a_sweep_is_one_row_per_trial_in_a_fixed_order(local):
    assert len(local) == 8
    assert list(local.columns[:6]) == ["gait", "terrain", "speed", "speed_index", "rep", "seed"]
    keys = quadgait.sweep_trials(**SMALL)
    assert local[["gait", "terrain", "speed", "rep", "seed"]].equals(keys[["gait", "terrain", "speed", "rep", "seed"]])
    assert local["success"].all()
    assert (local["cot"] > 0).all() and (local["stb"] > 0).all()


def test_the_thread_count_does_not_change_the_rows(local):
    two = quadgait.sweep(**SMALL, jobs=2)
    assert comparable(two).equals(comparable(local))


def test_a_sweep_into_a_folder_resumes(tmp_path, local):
    first = quadgait.sweep(**SMALL, jobs=2, out=tmp_path)
    assert comparable(first).equals(comparable(local))
    with pytest.raises(OSError, match="resume"):
        quadgait.sweep(**SMALL, out=tmp_path)
    again = quadgait.sweep(**SMALL, out=tmp_path, resume=True)
    assert comparable(again).equals(comparable(local))


def test_a_dask_local_cluster_on_localhost_gives_the_same_rows(local):
    distributed = pytest.importorskip("distributed", reason="dask[distributed] is in python/requirements-test.txt")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        with distributed.Client(cluster) as client:
            on_dask = quadgait.sweep(**SMALL, client=client)
    assert comparable(on_dask).equals(comparable(local))


def test_a_map_from_the_sweep_and_the_strategy_table(local):
    m = quadgait.build_map(local)
    assert m.speeds == [0.5, 1.2]
    # Each entry is the gait of lowest mean J_e = c·STB + (1 − c)·CoT at its speed (SPEC §6), computed
    # here from the rows; the two gaits differ in J_e enough to tell (no near-tie decides the check).
    means = local.assign(terrain=local["terrain"].str.split(":").str[0]).groupby(["terrain", "speed", "gait"])[["cot", "stb"]].mean()
    assert {(t, c) for t, c, _ in m.rows} == {(t, c) for t in ("flat", "slope") for c in (0.1, 0.3, 0.5, 0.7, 0.9)}
    for terrain, c, gaits in m.rows:
        for speed, gait in zip(m.speeds, gaits):
            j = {g: c * means.loc[(terrain, speed, g), "stb"] + (1 - c) * means.loc[(terrain, speed, g), "cot"] for g in ("trot", "trot-run")}
            assert gait == min(j, key=j.get), f"{terrain} c={c} at {speed} m/s: the map says {gait}, J_e {j}"
            assert m.lookup(terrain, c, speed) == gait
    table = quadgait.strategy(m, course="flat-slope", runs=1, sweep=local)
    assert list(table["method"]) == ["trot", "trot-run", "Wang's method", "multi-gait c=0.1", "multi-gait c=0.3", "multi-gait c=0.5", "multi-gait c=0.7", "multi-gait c=0.9"]
    for q in ("cot", "stb", "j_e"):
        assert (table[f"{q}_low"] <= table[q]).all() and (table[q] <= table[f"{q}_high"]).all(), q
    # One run each on the same course and speed: every fixed gait and every map method walked it, and a
    # method's J_e is c·STB + (1 − c)·CoT of its own run (c = 0.5 for the fixed gaits' and Wang's J_e).
    assert (table["successes"] == 1).all(), table[["method", "successes"]]
    assert table["j_e"].to_numpy() == pytest.approx((0.5 * table["stb"] + 0.5 * table["cot"]).to_numpy(), rel=1e-9)
    assert (table["runs"] == 1).all()
    assert len(table.attrs["runs"]) == 8 and len(table.attrs["speeds"]) == 1
    assert table.attrs["strategy"] == "multi-gait c=0.5" and len(table.attrs["comparisons"]) == 7
    # The held-out evaluation seeds are `quadgait reproduce`'s alone.
    with pytest.raises(ValueError, match="seed: run seeds 7340000..=7340000 reach the held-out evaluation seeds"):
        quadgait.strategy(m, course="flat-slope", runs=1, seed=7_340_000, sweep=local)
    # The sweep ran the Go2's motors (the default); every row has its electrical CoT, never below the
    # mechanical one, and a map can be built from it.
    assert (local["cot_electrical"] >= local["cot"]).all()
    electrical = quadgait.build_map(local, energy="electrical")
    assert electrical.speeds == m.speeds


def test_the_incline_map_and_the_adaptive_strategy_on_a_speed_profile(local):
    # The small sweep is flat and 12° only: an incline map of two inclines, every cell eligible or listed;
    # its speeds are the swept two and their midpoint (eligible there only where eligible at both).
    incline = quadgait.build_incline_map(local)
    assert incline["inclines"] == [0.0, 12.0] and incline["speeds"] == pytest.approx([0.5, 0.85, 1.2])
    cells = [c for row in incline["rows"] for c in row["cells"]]
    assert len(cells) == 2 * 3 * 5
    assert sum(not c["eligible"] for c in cells) == len(incline["source"]["fallbacks"])
    # The maps of the views of the ground ahead, on the same grid; with no crossing swept they differ
    # from the blind map nowhere.
    assert sorted(incline["ahead"]) == ["drop", "rise", "same"]
    assert all(incline["ahead"][v]["rows"] == incline["rows"] for v in incline["ahead"])
    table = quadgait.strategy(quadgait.build_map(local), course="sections:3/0,2/12", runs=2, sweep=local, incline_map=incline, methods=["trot", "wang", "adaptive c=0.5", "lookahead c=0.5"])
    assert list(table["method"]) == ["trot", "Wang's method", "adaptive c=0.5", "lookahead c=0.5"]
    assert table.attrs["strategy"] == "lookahead c=0.5"
    assert [c["baseline"] for c in table.attrs["comparisons"]] == ["trot", "Wang's method", "adaptive c=0.5"]
    assert all(c["strategy_wins"] + c["ties"] + c["baseline_wins"] == 2 for c in table.attrs["comparisons"])
    # The selector's counts are quadgait's strategies' alone: a fixed gait and Wang's keep none.
    fixed = table[table["method"].isin(["trot", "Wang's method"])]
    assert (fixed[["fallbacks", "outside", "kept", "late"]] == 0).all().all()
    # A map without the views (a file from before them) still serves the blind strategy, not lookahead.
    blind = {k: v for k, v in incline.items() if k != "ahead"}
    with pytest.raises(ValueError, match="lookahead c=0.5 needs the incline maps of the views"):
        quadgait.strategy(quadgait.build_map(local), course="sections:3/0,2/12", runs=1, sweep=local, incline_map=blind, methods=["lookahead c=0.5"])
    with pytest.raises(ValueError, match="needs an incline map"):
        quadgait.strategy(quadgait.build_map(local), course="speed-profile", runs=1, methods=["adaptive c=0.5"])
    with pytest.raises(ValueError, match="methods"):
        quadgait.strategy(quadgait.build_map(local), runs=1, methods=["gallop"])
    with pytest.raises(quadgait.ConfigError, match="mean_speed"):
        quadgait.build_incline_map(local.drop(columns=["mean_speed"]))


def test_bad_sweep_arguments_raise_value_error(local):
    with pytest.raises(ValueError, match="speeds"):
        quadgait.sweep(speeds=[-1.0], gaits=["trot"], terrains=["flat"], reps=1)
    with pytest.raises(ValueError, match="gallop"):
        quadgait.sweep(speeds=[1.0], gaits=["gallop"], terrains=["flat"], reps=1)
    with pytest.raises(ValueError, match="terrains"):
        quadgait.sweep(speeds=[1.0], gaits=["trot"], terrains=["lava"], reps=1)
    with pytest.raises(ValueError, match="reps"):
        quadgait.sweep(reps=0)
    with pytest.raises(ValueError, match="jobs"):
        quadgait.sweep(**SMALL, jobs=0)
    with pytest.raises(ValueError, match="missing: cot"):
        quadgait.build_map(local.drop(columns=["cot"]))
    with pytest.raises(ValueError, match="course"):
        quadgait.strategy(quadgait.build_map(local), course="flat")
    with pytest.raises(ValueError, match="energy"):
        quadgait.build_map(local, energy="thermal")
    with pytest.raises(ValueError, match="actuators"):
        quadgait.sweep(speeds=[1.0], gaits=["trot"], terrains=["flat"], reps=1, actuators="real")
    with pytest.raises(TypeError, match="GaitMap"):
        quadgait.strategy("map.json")


def test_a_sweeps_settings_reach_its_trials_and_its_results_header(tmp_path):
    df = quadgait.sweep(speeds=[0.5], gaits=["trot"], terrains=["flat"], reps=1, duration=0.5, jobs=1, out=tmp_path, controller={"mu": 0.5}, sensors={"imu_rate": 250.0})
    assert len(df) == 1
    header = json.loads((tmp_path / "results.jsonl").read_text().splitlines()[0])
    assert header["config"]["settings"] == {"controller": {"mu": 0.5}, "sensors": {"imu_rate": 250.0}}
    assert header["settings"]["controller"]["mu"] == 0.5 and header["settings"]["sensors"]["imu_rate"] == 250.0
    assert header["settings"]["controller"]["f_max"] == 220.0
    with pytest.raises(quadgait.ConfigError, match="unknown field `imu_rat`"):
        quadgait.sweep(speeds=[0.5], gaits=["trot"], terrains=["flat"], reps=1, duration=0.5, sensors={"imu_rat": 250.0})


def test_a_sweep_on_mujoco_records_its_engine_in_its_results_header(tmp_path):
    frame = quadgait.sweep(speeds=[0.5], gaits=["trot"], terrains=["flat"], reps=1, duration=1.0, jobs=1, out=tmp_path, engine="mujoco", friction=0.8)
    assert list(frame["success"]) == [True]
    header = json.loads((tmp_path / "results.jsonl").read_text().splitlines()[0])
    assert header["settings"]["engine"] == "mujoco" and header["settings"]["plant"]["friction"] == 0.8
    rapier = quadgait.sweep(speeds=[0.5], gaits=["trot"], terrains=["flat"], reps=1, duration=1.0, jobs=1)
    assert list(frame["cot"]) != list(rapier["cot"])
