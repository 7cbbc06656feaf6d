"""Rig.ik: the report of `kinema ik` (R.json), with every goal it takes."""
import json

import numpy as np
import pytest

import kinema
from conftest import FIGURE, run_cli


def cli_report(tmp_path, *options):
    out = tmp_path / "R.json"
    run_cli("ik", FIGURE, *options, "--out", out)
    return json.loads(out.read_text())


def assert_same_report(report, expected):
    np.testing.assert_array_equal(report["angles"], np.array(expected["angles"]))
    np.testing.assert_array_equal(report["tips"], np.array(expected["tips"]))
    for key in ("effectors", "objective", "iterations", "converged", "solver"):
        assert report[key] == expected[key], key
    assert report["seconds"] >= 0


@pytest.mark.parametrize("solver", ["lm", "pgd", "pgd-analytic"])
def test_ik_reports_what_kinema_ik_writes(tmp_path, solver):
    rig = kinema.load(FIGURE)
    hand = rig.bone_names[7]
    goal = rig.tips()[7] + [0.15, -0.1, 0.2]
    report = rig.ik(targets={hand: goal}, solver=solver, max_iterations=40)
    expected = cli_report(tmp_path, "--target", f"{hand}=" + ",".join(repr(float(x)) for x in goal),
                          "--solver", solver, "--max-iters", "40")
    assert_same_report(report, expected)
    assert report["angles"].shape == (16, 3) and report["tips"].shape == (1, 3)


def test_orientations_poles_chains_and_weights_are_the_command_lines(tmp_path):
    rig = kinema.load(FIGURE)
    tips = rig.tips()
    goals = {7: tips[7] + [0.1, 0.1, 0.0], 11: tips[11] + [-0.1, 0.0, 0.1]}
    q = np.array([0.9, 0.1, 0.3, 0.2])
    q /= np.linalg.norm(q)
    report = rig.ik(targets=goals, orient={7: q}, pole={11: [0.0, 1.0, 2.0]}, chain={11: 2}, weights={7: (1.0, 0.5)})
    numbers = lambda v: ",".join(repr(float(x)) for x in v)
    expected = cli_report(tmp_path, "--target", f"7={numbers(goals[7])}", "--target", f"11={numbers(goals[11])}",
                          "--orient", f"7={numbers(q)}", "--pole", "11=0,1,2", "--chain", "11=2",
                          "--weight", "7=1,0.5")
    assert_same_report(report, expected)
    assert report["effectors"][0]["orientation_error_deg"] is not None
    assert report["effectors"][1]["orientation_error_deg"] is None


def test_ik_rejects_goals_for_bones_it_does_not_move_and_unknown_solvers():
    rig = kinema.load(FIGURE)
    with pytest.raises(ValueError, match="at least one target"):
        rig.ik(targets={})
    with pytest.raises(ValueError, match="no bone named \"tail\""):
        rig.ik(targets={"tail": (0, 0, 0)})
    with pytest.raises(ValueError, match="has no target"):
        rig.ik(targets={7: (0, 0, 0)}, pole={11: (0, 0, 0)})
    with pytest.raises(ValueError, match="3 numbers"):
        rig.ik(targets={7: (0, 0)})
    with pytest.raises(ValueError, match="solver"):
        rig.ik(targets={7: (0, 0, 0)}, solver="newton")
