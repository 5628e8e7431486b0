"""The gait layer from Python: the gait table, FSM paths and velocity-gait maps."""

import json

import pytest

import quadgait


def test_the_five_gaits_with_their_spec_parameters():
    table = {g["name"]: g for g in quadgait.gaits()}
    assert list(table) == ["walk", "trot", "bound", "run", "trot-run"]
    assert table["walk"]["duty_factor"] == 0.75
    assert table["trot"]["phase"] == [0.5, 0.0, 0.0, 0.5]
    assert all(0 < g["duty_factor"] < 1 and g["period"] > 0 for g in table.values())


def test_fsm_paths_follow_the_table_and_never_join_run_and_trot_run():
    for a in ["walk", "trot", "bound", "run", "trot-run"]:
        for b in ["walk", "trot", "bound", "run", "trot-run"]:
            path = quadgait.fsm_path(a, b)
            assert path[0] == a and path[-1] == b
            assert len(path) <= 4, "at most three actions"
            for x, y in zip(path, path[1:]):
                assert {x, y} != {"run", "trot-run"}, f"{a} → {b}: {path}"
    assert quadgait.fsm_path("trot", "trot") == ["trot"]


def test_unknown_gait_names_raise_value_error_listing_the_valid_ones():
    with pytest.raises(ValueError, match="target: 'gallop'.*walk, trot, bound, run, trot-run"):
        quadgait.fsm_path("trot", "gallop")


def map_json():
    entries = [{"terrain": t, "c": c, "gaits": ["trot", "trot-run"] if t == "slope" else ["walk", "trot"]} for t in ["flat", "slope"] for c in [0.1, 0.5, 0.9]]
    return json.dumps({"speeds": [0.5, 1.5], "entries": entries})


def test_a_map_loads_answers_and_saves(tmp_path):
    m = quadgait.GaitMap.from_json(map_json())
    assert m.speeds == [0.5, 1.5]
    assert m.lookup("flat", 0.5, 0.4) == "walk"
    assert m.lookup("flat", 0.5, 1.2) == "trot"
    assert m.lookup("slope", 0.9, 3.0) == "trot-run"
    assert ("slope", 0.1, ["trot", "trot-run"]) in m.rows
    path = tmp_path / "map.json"
    m.save(path)
    assert quadgait.GaitMap.load(path) == m
    assert quadgait.GaitMap.load(str(path)).to_json() == m.to_json()


def test_bad_maps_and_queries_raise_the_right_exceptions(tmp_path):
    with pytest.raises(FileNotFoundError, match="no-such-map.json"):
        quadgait.GaitMap.load(tmp_path / "no-such-map.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"speeds": [1.0, 0.5], "entries": []}')
    with pytest.raises(ValueError, match="bad.json"):
        quadgait.GaitMap.load(bad)
    m = quadgait.GaitMap.from_json(map_json())
    with pytest.raises(ValueError, match="terrain"):
        m.lookup("ice", 0.5, 1.0)
    with pytest.raises(ValueError):
        m.lookup("flat", 0.3, 1.0)  # c not in the map
    with pytest.raises(ValueError):
        m.lookup("flat", 0.5, float("nan"))
