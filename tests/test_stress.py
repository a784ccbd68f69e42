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


def _stress(policy, conditions, out, episodes=1):
    return S.main([policy, "--env", "PandaGraspCube", "--episodes", str(episodes), "--workers", "1",
                   "--conditions", *conditions, "--out", str(out)])


def test_a_rerun_into_its_folder_reuses_and_goes_on_and_other_settings_are_refused_up_front(tmp_path, monkeypatch, capsys):
    out = tmp_path / "st"
    assert _stress("zero", ["none", "delay_4ms"], out) == 0
    files = {p.name: p.read_bytes() for p in out.iterdir()}
    real_evaluate = S.evaluate
    monkeypatch.setattr(S, "evaluate", _no_evaluation)
    capsys.readouterr()
    # another policy or episode count, whether or not its conditions are already there: refused, one line, nothing written
    for policy, conditions, episodes, differs in (("scripted", ["none"], 1, "checkpoint"), ("scripted", ["delay_8ms"], 1, "checkpoint"),
                                                  ("zero", ["delay_20ms"], 2, "episodes")):
        assert _stress(policy, conditions, out, episodes) == 2
        error = capsys.readouterr().err
        assert error.count("\n") == 1 and str(out) in error and f"other settings ({differs})" in error
        assert {p.name: p.read_bytes() for p in out.iterdir()} == files
    # the same settings: reused, nothing evaluated
    assert _stress("zero", ["delay_4ms", "none"], out) == 0
    assert capsys.readouterr().out.count("(reused)") == 2
    # the same settings and a new condition: only it runs; the table shows every condition the folder holds
    calls = []
    monkeypatch.setattr(S, "evaluate", lambda *a, **k: calls.append(k["perturbations"]) or real_evaluate(*a, **k))
    assert _stress("zero", ["none", "delay_20ms"], out) == 0
    assert calls == [{"action_delay": 5}]
    text = (out / "stress.md").read_text()
    assert all(f"| {name} |" in text for name in ("none", "delay_4ms", "delay_20ms")) and text.startswith("zero on PandaGraspCube")
    assert (out / "none.json").read_bytes() == files["none.json"]


def test_a_condition_given_twice_is_refused():
    with pytest.raises(ValueError, match=r"condition\(s\) none given twice"):
        S.stress("zero", "PandaGraspCube", {}, 1, 0, 1, ["none", "delay_4ms", "none"], None)
