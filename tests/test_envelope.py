"""The envelope: success along one axis, every point on the same episodes, checked and resumable."""

import json
from pathlib import Path

import pytest

from rs_panda_grasp import envelope as E
from rs_panda_grasp.evaluate import evaluate

SHIPPED_BASE = Path(__file__).resolve().parents[1] / "runs" / "recommended" / "base"


def _no_evaluation(*args, **kwargs):
    raise AssertionError("an evaluation ran")


def test_points_differ_by_the_axis_alone_and_equal_a_plain_evaluation(tmp_path):
    out = tmp_path / "env"
    lines = []
    results, trained = E.envelope(["scripted"], "joint_noise", [0.0, 0.05], "PandaGraspCube",
                                  {"object_xy_range": [0.02, 0.02]}, {}, 2, 7, 1, out, log=lines.append)
    assert trained == {"scripted": None}
    points = results["scripted"]
    assert set(points) == {"0.0", "0.05"}
    for label, result in points.items():
        assert result["env_options"]["joint_noise"] == float(label)
        assert result["env_options"]["object_xy_range"] == [0.02, 0.02]
        assert [e["seed"] for e in result["per_episode"]] == [7, 8]
        stored = json.loads((out / "scripted" / f"joint_noise={label}.json").read_text())
        assert stored["successes"] == result["successes"]
    plain = evaluate("scripted", "PandaGraspCube", {"object_xy_range": [0.02, 0.02], "joint_noise": 0.05}, 2, 7, 1)
    assert [e["return"] for e in plain["per_episode"]] == [e["return"] for e in points["0.05"]["per_episode"]]
    # the noise moved the starts: the two points' episodes differ
    assert [e["return"] for e in points["0.0"]["per_episode"]] != [e["return"] for e in points["0.05"]["per_episode"]]
    assert len(lines) == 2 and all("s)" in line for line in lines)


def test_a_rerun_reuses_its_points_and_refuses_other_settings_before_anything_runs(tmp_path, monkeypatch):
    out = tmp_path / "env"
    first, _ = E.envelope(["zero"], "joint_noise", [0.0, 0.03], "PandaGraspCube", {}, {}, 1, 3, 1, out, log=lambda s: None)
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    lines = []
    again, _ = E.envelope(["zero"], "joint_noise", [0.0, 0.03], "PandaGraspCube", {}, {}, 1, 3, 1, out, log=lines.append)
    assert again == first and all(line.endswith("(reused)") for line in lines)
    stored = (out / "zero" / "joint_noise=0.03.json").read_text()
    # another seed, another episode count, another fixed option: refused, nothing evaluated, nothing rewritten
    for seed, episodes, options in ((4, 1, {}), (3, 2, {}), (3, 1, {"object_xy_range": [0.01, 0.01]})):
        with pytest.raises(ValueError, match="other settings"):
            E.envelope(["zero"], "joint_noise", [0.0, 0.03], "PandaGraspCube", options, {}, episodes, seed, 1, out)
    assert (out / "zero" / "joint_noise=0.03.json").read_text() == stored


def test_a_perturbation_axis_perturbs_and_leaves_the_task_options(tmp_path):
    results, _ = E.envelope(["scripted"], "grasp_friction_scale", [1.0, 0.1], "PandaGraspCube", {}, {}, 1, 0, 1, None,
                            log=lambda s: None)
    assert results["scripted"]["1.0"]["perturbations"] == {}
    assert results["scripted"]["0.1"]["perturbations"] == {"grasp_friction_scale": 0.1}
    assert "grasp_friction_scale" not in results["scripted"]["0.1"]["env_options"]


@pytest.mark.parametrize("policies, values, match", [
    (["scripted"], [0.0, 0.7], "joint_noise 0.7 for scripted: joint_noise must be"),
    (["scripted"], [0.02, 0.02], "given twice"),
    (["scripted"], ["many"], "not a number"),
    (["scripted", "scripted"], [0.0], "given twice"),
    (["scripted"], [], "at least one value"),
])
def test_bad_points_are_named_before_anything_runs(tmp_path, monkeypatch, policies, values, match):
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    with pytest.raises(ValueError, match=match):
        E.envelope(policies, "joint_noise", values, "PandaGraspCube", {}, {}, 1, 0, 1, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_a_missing_policy_and_an_off_table_position_are_named(tmp_path, monkeypatch):
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    with pytest.raises(FileNotFoundError):
        E.envelope([str(tmp_path / "nothing")], "joint_noise", [0.0], "PandaGraspCube", {}, {}, 1, 0, 1, None)
    with pytest.raises(ValueError, match=r"object_xy_range \[0.5,0.5\] for scripted: .*off the table"):
        E.envelope(["scripted"], "object_xy_range", [[0.1, 0.1], [0.5, 0.5]], "PandaGraspCube", {}, {}, 1, 0, 1, None)


def _result(successes: int, episodes: int, distinct: int | None = None) -> dict:
    distinct = episodes if distinct is None else distinct
    return {"successes": successes, "episodes": episodes, "distinct_episodes": distinct,
            "distinct_successes": min(successes, distinct), "success_rate_ci95": [0.0, 1.0]}


def test_held_up_to_is_the_last_value_of_an_unbroken_run_in_the_order_given():
    values = [[0.04, 0.04], [0.08, 0.02], [0.12, 0.12]]
    results = {"[0.04,0.04]": _result(100, 100), "[0.08,0.02]": _result(95, 100), "[0.12,0.12]": _result(94, 100)}
    assert E.held_up_to(results, values, 0.95) == [0.08, 0.02]
    assert E.held_up_to(results, values, 0.9) == [0.12, 0.12]
    # outward may run downwards (less friction): the order given, not the numbers, says which way
    friction = {"1.0": _result(100, 100), "0.5": _result(96, 100), "0.1": _result(70, 100)}
    assert E.held_up_to(friction, [1.0, 0.5, 0.1], 0.95) == 0.5
    results["[0.04,0.04]"] = _result(10, 100)  # a fall at the first value ends the run even if later ones hold
    assert E.held_up_to(results, values, 0.95) is None
    # one distinct episode succeeding is one trial, counted as such (it holds), not as 100
    assert E.held_up_to({"0": _result(100, 100, distinct=1)}, [0], 0.95) == 0


def test_the_command_writes_the_table_and_the_plot_and_names_bad_input(tmp_path, capsys):
    out = tmp_path / "env"
    assert E.main(["zero", "scripted", "--env", "PandaGraspCube", "--axis", "joint_noise", "0", "0.04",
                   "--episodes", "1", "--workers", "1", "--out", str(out)]) == 0
    text = (out / "envelope.md").read_text()
    assert "| joint_noise | `zero` | `scripted` |" in text and "| 0.04 |" in text and "seeds 424242-424242" in text
    assert "- `zero` holds 95% not at the smallest value" in text
    assert (out / "envelope.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    for argv in (["--json", "x.json"], ["--out", str(out / "envelope.md")]):  # no --json: one JSON a point; --out a file
        with pytest.raises(SystemExit) as exit_:
            E.main(["zero", "--axis", "joint_noise", "0", *argv])
        assert exit_.value.code == 2
    assert E.main(["zero", "--axis", "joint_noise", "0", "--env-option", "joint_noise=0.02"]) == 2
    assert E.main(["zero", "--axis", "joint_noise"]) == 2
    assert E.main(["zero", "--axis", "joint_noise", "0", "--threshold", "1.5"]) == 2
    assert E.main(["zero", "--axis", "joint_noise", "0", "--workers", "0"]) == 2
    errors = capsys.readouterr().err
    assert "unrecognized arguments: --json" in errors and "envelope.md is a file, not a folder" in errors and "also fixed" in errors and "at least one value" in errors and "--threshold" in errors
    assert "workers must be >= 1" in errors


@pytest.mark.skipif(not SHIPPED_BASE.is_dir(), reason="the shipped base is not in this checkout")
def test_a_checkpoint_reports_the_value_it_trained_with():
    results, trained = E.envelope([str(SHIPPED_BASE)], "joint_noise", [0.04], "PandaGraspCube", {}, {}, 1, 0, 1, None,
                                  log=lambda s: None)
    assert trained == {str(SHIPPED_BASE): 0.02}
    assert results[str(SHIPPED_BASE)]["0.04"]["env_options"]["joint_noise"] == 0.04
    summary = E.summary("joint_noise", [0.04], results, trained, 0.95)
    assert "(trained with joint_noise=0.02)" in summary


def test_a_hard_reset_is_refused_at_a_dynamics_point_before_the_first_point_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    with pytest.raises(ValueError, match=r"^--axis object_mass_scale 2.0 for scripted: dynamics perturbations need hard_reset=False"):
        E.envelope(["scripted"], "object_mass_scale", [1.0, 2.0], "PandaGraspCube", {"hard_reset": True}, {}, 1, 0, 1,
                   tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_two_spellings_of_one_path_are_one_policy_and_one_point_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert E.policy_slug("runs/x/base") == E.policy_slug("runs/x/base/") == E.policy_slug("./runs/x/base") \
        == E.policy_slug(str(tmp_path / "runs" / "x" / "base")) == "runs_x_base"
    assert E.policy_slug("scripted") == "scripted" and E.policy_slug("runs/x/base2") != "runs_x_base"
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    for policies in (["runs/x/base", "runs/x/base/"], ["runs/x/base", str(tmp_path / "runs/x/base")]):
        with pytest.raises(ValueError, match=r"^policy .* is given twice \(as runs/x/base and "):
            E.envelope(policies, "joint_noise", [0.0], "PandaGraspCube", {}, {}, 1, 0, 1, tmp_path / "out")
    # two policies whose folders would be one would overwrite each other's points: refused
    with pytest.raises(ValueError, match="would share the point folder runs_x_base"):
        E.envelope(["runs/x_base", "runs/x/base"], "joint_noise", [0.0], "PandaGraspCube", {}, {}, 1, 0, 1, tmp_path / "out")
    assert not (tmp_path / "out").exists()


@pytest.mark.skipif(not SHIPPED_BASE.is_dir(), reason="the shipped base is not in this checkout")
def test_a_point_of_one_spelling_is_reused_by_another(tmp_path, monkeypatch):
    out = tmp_path / "env"
    monkeypatch.chdir(SHIPPED_BASE.parent)  # the folder is named relative to the working folder: one for both
    first, _ = E.envelope([str(SHIPPED_BASE)], "joint_noise", [0.0], "PandaGraspCube", {}, {}, 1, 0, 1, out, log=lambda s: None)
    monkeypatch.setattr(E, "evaluate", _no_evaluation)
    again, _ = E.envelope(["base/"], "joint_noise", [0.0], "PandaGraspCube", {}, {}, 1, 0, 1, out, log=lambda s: None)
    assert again["base/"] == first[str(SHIPPED_BASE)]
    assert [p.name for p in out.iterdir()] == ["base"]
