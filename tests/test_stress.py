"""stress: every condition checked before the first runs; an --out folder holds one run's settings."""

import pytest

from rs_panda_grasp import stress as S


def _no_evaluation(*args, **kwargs):
    raise AssertionError("an evaluation ran")


def test_a_hard_reset_is_refused_for_a_dynamics_condition_before_the_first_condition_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(S, "evaluate", _no_evaluation)
    out = tmp_path / "st"
    assert S.main(["scripted", "--env", "PandaGraspCube", "--env-option", "hard_reset=true", "--episodes", "1",
                   "--workers", "1", "--conditions", "none", "mass_x2", "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert error.startswith("error: condition mass_x2: dynamics perturbations need hard_reset=False") and error.count("\n") == 1
    assert not out.exists()
