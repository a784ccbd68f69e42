"""The report's PPO-against-SAC section: which runs it pairs, how it smooths, what it writes."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import imageio.v3 as iio
import pytest
import yaml

from rs_panda_grasp.report_algorithms import final_steps, first_reaching, pair_ppo_sac, ppo_against_sac, q0_success_curve
from rs_panda_grasp.report_runs import load_run

COLUMNS = ["timesteps", "wall_seconds", "episodes", "mean_return", "success_rate", "q0_episodes", "q0_success_rate"]


def _stage(root: Path, run: str, config: dict, rows: list[list[float]]) -> Path:
    stage = root / run / "base"
    stage.mkdir(parents=True)
    (stage / "stage.yaml").write_text(yaml.safe_dump({"index": 0, "name": "base", **config}))
    with (stage / "progress.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(rows)
    return stage


@pytest.fixture
def runs(tmp_path):
    cube = {"env": "PandaGraspCube", "env_options": {"horizon": 600}}
    # SAC: 4 episodes a row, all from q0; lifts from the third row on
    _stage(tmp_path, "sac_base_sbx", {**cube, "algo": "sac", "timesteps": 40}, [[10 * i, 100.0 * i, 4, 0, float(i >= 3), 4, float(i >= 3)] for i in range(1, 5)])
    # PPO from scratch on the same task with warm starts: judged on its q0 episodes only
    warm = {**cube, "env_options": {"horizon": 600, "scripted_start": 0.8}, "scripted_start_final": 0.0}
    _stage(tmp_path, "practical", {**warm, "algo": "ppo", "timesteps": 30}, [[10, 5.0, 16, 0, 0.9, 4, 0.0], [20, 10.0, 16, 0, 0.9, 4, 1.0]])
    # not the same task: randomised positions, a warm start from another stage, another env, a longer run of each
    _stage(tmp_path, "robust", {**cube, "algo": "ppo", "timesteps": 900, "env_options": {"object_xy_range": [0.08, 0.08]}}, [[10, 1.0, 16, 0, 1, 16, 1]])
    _stage(tmp_path, "adapted", {**cube, "algo": "ppo", "timesteps": 900, "start_from": "x"}, [[10, 1.0, 16, 0, 1, 16, 1]])
    _stage(tmp_path, "moving", {"env": "PandaGraspMovingCube", "algo": "ppo", "timesteps": 900}, [[10, 1.0, 16, 0, 1, 16, 1]])
    return tmp_path


def test_pairs_sac_with_the_ppo_run_that_learned_its_task_from_scratch(runs):
    ppo, sac, why_not = pair_ppo_sac(runs, runs / "recommended")
    assert ppo.path.parent.name == "practical" and sac.path.parent.name == "sac_base_sbx" and why_not == ""


def test_pairs_by_task_whatever_the_names_and_prefers_the_reports_own_run(runs):
    """A randomised SAC run (named without "sac") pairs with the randomised PPO run, not with the first SAC
    folder by name; reported from the randomised PPO run itself, that run is the PPO side."""
    jitter = {"env": "PandaGraspCube", "env_options": {"horizon": 600, "object_xy_range": [0.08, 0.08]}, "algo": "sac", "timesteps": 40}
    _stage(runs, "off_policy_jitter", jitter, [[10, 100.0, 4, 0, 0.0, 4, 0.0]])
    ppo, sac, _ = pair_ppo_sac(runs, runs / "robust")
    assert (ppo.path.parent.name, sac.path.parent.name) == ("robust", "off_policy_jitter")
    ppo, sac, _ = pair_ppo_sac(runs, runs / "practical")
    assert (ppo.path.parent.name, sac.path.parent.name) == ("practical", "sac_base_sbx")


def test_without_a_pair_the_reason_names_each_task(runs):
    (runs / "practical" / "base" / "stage.yaml").unlink()  # the only PPO run on the SAC run's task
    ppo, sac, why_not = pair_ppo_sac(runs, runs / "recommended")
    assert ppo is None and sac.path.parent.name == "sac_base_sbx"
    assert "the task of sac_base_sbx, PandaGraspCube (no randomisation)" in why_not
    assert "robust: PandaGraspCube (object_xy_range [0.08, 0.08])" in why_not and "moving: PandaGraspMovingCube" in why_not


def test_curve_is_a_rolling_mean_over_q0_episodes_and_reports_its_first_crossing():
    rows = [{"timesteps": 10.0 * i, "wall_seconds": float(i), "episodes": 16.0, "success_rate": 1.0,
             "q0_episodes": 2.0, "q0_success_rate": float(i % 2)} for i in range(1, 7)]
    curve = q0_success_curve(rows, window=4)  # the last 4 q0 episodes: two rows
    assert [p["success"] for p in curve] == [1.0, 0.5, 0.5, 0.5, 0.5, 0.5]
    assert first_reaching(curve, 0.75) == curve[0] and first_reaching(curve, 0.9) == curve[0]
    assert first_reaching([{**p, "success": 0.2} for p in curve], 0.5) is None
    plain = q0_success_curve([{k: v for k, v in r.items() if not k.startswith("q0")} for r in rows], window=100)
    assert [p["success"] for p in plain] == [1.0] * 6  # no q0 columns: the training success rate


def test_section_writes_the_figure_and_one_row_per_algorithm(runs):
    lines: list[str] = []
    missing: list[str] = []
    (runs / "recommended").mkdir()
    ppo_against_sac(runs, runs / "recommended", runs, episodes=5, workers=1, lines=lines, missing=missing)
    assert not missing
    ppo_row = next(line for line in lines if line.startswith("| `practical/base (ppo, unfinished)` |"))
    sac_row = next(line for line in lines if line.startswith("| `sac_base_sbx/base (sac, unfinished)` |"))
    assert "| 80% -> 0% scripted warm starts | 20 | 10 s | 2 | 20, 10 s | - | missing | missing |" in ppo_row
    assert "| q0 | 40 | 400 s | 0 | 40, 400 s |" in sac_row  # 8 of its 16 q0 episodes lifted by row 4: 50%
    assert iio.imread(runs / "ppo_vs_sac.png").std() > 1


def test_section_says_what_is_missing(tmp_path):
    lines: list[str] = []
    missing: list[str] = []
    ppo_against_sac(tmp_path, tmp_path / "recommended", tmp_path, 5, 1, lines, missing)
    assert lines[-2] == f"missing: no run under {tmp_path} whose first stage is SAC from scratch" and lines[-1] == ""
    assert missing == [f"PPO/SAC comparison: no run under {tmp_path} whose first stage is SAC from scratch"]


def test_the_table_says_from_which_step_the_handed_on_weights_are(runs):
    """A stage that selected an earlier checkpoint (select: best) is evaluated at that step, not at its curve's end."""
    stage_dir = runs / "sac_base_sbx" / "base"
    assert final_steps(load_run(runs / "sac_base_sbx").stages[0]) == "-"  # unfinished: no final/
    (stage_dir / "final").mkdir()
    (stage_dir / "final" / "model.zip").write_bytes(b"")
    (stage_dir / "final" / "checkpoint.json").write_text(json.dumps({"num_timesteps": 1_000_000, "wall_seconds": 1.0}))
    (stage_dir / "DONE").write_text("x")
    assert final_steps(load_run(runs / "sac_base_sbx").stages[0]) == "1,000,000"


def test_a_cloned_stage_is_not_from_scratch_and_the_table_counts_the_stage_to_its_end(runs):
    """DAgger's steps and seconds are not on the curve, so a cloned SAC stage is no "from scratch" side; the
    steps and wall-clock columns are the last weights' (last/checkpoint.json), not the last logged row."""
    cloned = {"env": "PandaGraspCube", "env_options": {"horizon": 600}, "algo": "sac", "timesteps": 40, "pretrain": {"rounds": 2}}
    _stage(runs, "aaa_cloned_sac", cloned, [[10, 100.0, 4, 0, 1.0, 4, 1.0]])
    ppo, sac, _ = pair_ppo_sac(runs, runs / "aaa_cloned_sac")
    assert sac.path.parent.name == "sac_base_sbx"
    last = runs / "sac_base_sbx" / "base" / "last"
    last.mkdir()
    (last / "checkpoint.json").write_text(json.dumps({"num_timesteps": 48, "wall_seconds": 480.0}))
    lines, missing = [], []
    ppo_against_sac(runs, runs / "recommended", runs, 1, 1, lines, missing)
    row = next(line for line in lines if line.startswith("| `sac_base_sbx/base"))
    assert "| 48 | 480 s | 0 |" in row  # 48 steps in 480 s, not the last row's 40 in 400 s


def test_the_curves_overlay_the_other_algorithm_of_the_pair_whatever_the_names(runs, monkeypatch):
    """Reported from the SAC run, the overlay is its PPO pair's (the pairing is by task); before, it looked for a
    folder named *sac*, found none but itself, and said the SAC run was missing."""
    import rs_panda_grasp.report as report
    from rs_panda_grasp.report import _Context, _curves

    drawn: list[list[str]] = []
    monkeypatch.setattr(report, "plot_curves", lambda curves, *_: drawn.append(sorted(curves)) or True)

    def overlay(run_name: str) -> tuple[list[str], list[str]]:
        run_dir = runs / run_name
        context = _Context(load_run(run_dir), run_dir, runs, runs / "fig", {}, None, {}, 1, 1, "", [], [])
        (runs / "fig").mkdir(exist_ok=True)
        _curves(context)
        return context.lines, context.missing

    lines, missing = overlay("sac_base_sbx")
    assert not missing and "![against steps](report/curves_steps.png)" in lines
    assert drawn[0] == ["practical/base (ppo, unfinished)", "sac_base_sbx/base (sac, unfinished)"]
    (runs / "practical" / "base" / "stage.yaml").unlink()  # no PPO run on its task: the overlay is missing, and says which
    lines, missing = overlay("sac_base_sbx")
    assert missing == [f"a PPO run from scratch on this run's task under {runs} for the PPO/SAC overlay"]
