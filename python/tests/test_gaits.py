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


# SPEC §4's table of transitions: the actions a_ij the FSM answers event E_j with in state i, written
# out here as the gaits they pass through (a_ii: stay).
GAITS = ["walk", "trot", "bound", "run", "trot-run"]
ACTIONS = {
    "walk": ["a00", "a01", "a01 a12", "a01 a12 a23", "a01 a14"],
    "trot": ["a10", "a11", "a12", "a12 a23", "a14"],
    "bound": ["a21 a10", "a21", "a22", "a23", "a21 a14"],
    "run": ["a32 a21 a10", "a32 a21", "a32", "a33", "a32 a21 a14"],
    "trot-run": ["a41 a10", "a41", "a41 a12", "a41 a12 a23", "a44"],
}


def test_fsm_paths_are_the_spec_table_of_transitions():
    for a in GAITS:
        for b, actions in zip(GAITS, ACTIONS[a]):
            steps = [(GAITS[int(x[1])], GAITS[int(x[2])]) for x in actions.split()]
            expected = [a] + [to for frm, to in steps if frm != to]
            assert quadgait.fsm_path(a, b) == expected, f"{a} → {b}: {actions}"
            assert {"run", "trot-run"} not in [set(p) for p in zip(expected, expected[1:])]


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
