"""The report's learning curves: stages laid end to end, a stage still training drawn and labelled as such."""

from __future__ import annotations

import csv
from pathlib import Path

import yaml

from rs_panda_grasp.report_figures import chained_curves, plot_curves
from rs_panda_grasp.report_runs import load_run


def _stage(run: Path, name: str, index: int, rows: list[tuple[int, float, float]], done: bool) -> None:
    stage = run / name
    (stage / "final").mkdir(parents=True)
    (stage / "stage.yaml").write_text(yaml.safe_dump({"index": index, "name": name, "algo": "sac" if "sac" in run.name else "ppo"}))
    with (stage / "progress.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["timesteps", "wall_seconds", "mean_return", "success_rate"])
        w.writerows(rows)
    if done:
        (stage / "final" / "model.zip").write_bytes(b"x")
        (stage / "DONE").write_text("")


def test_stages_chain_in_steps_and_wall_clock_and_unfinished_ones_say_so(tmp_path):
    run = tmp_path / "recommended"
    _stage(run, "base", 0, [(100, 10.0, 1.0, 0.0), (300, 30.0, 2.0, 0.5)], done=True)
    _stage(run, "redundancy", 1, [(50, 5.0, 3.0, 1.0)], done=True)
    sac = tmp_path / "sac_base_sbx"
    _stage(sac, "base", 0, [(2400, 100.0, 25.0, 0.0)], done=False)

    curves = chained_curves(load_run(run))
    assert list(curves) == ["recommended/base (ppo)", "recommended/redundancy (ppo)"]
    (second,) = curves["recommended/redundancy (ppo)"]
    # the second stage starts where the first one ended: 300 steps and 30 s in
    assert second["_offset_steps"] == 300 and second["_offset_wall"] == 30.0

    sac_curves = chained_curves(load_run(sac))
    assert list(sac_curves) == ["sac_base_sbx/base (sac, unfinished)"]
    assert plot_curves({**curves, **sac_curves}, tmp_path / "steps.png", "steps")
    assert (tmp_path / "steps.png").stat().st_size > 0
    assert not plot_curves({}, tmp_path / "empty.png", "steps")


def test_the_report_finds_each_stage_role_whichever_obstacle_scene_the_last_stage_trained_on(tmp_path):
    from rs_panda_grasp.report_runs import classify

    def run_with(obstacle_env: str):
        run = tmp_path / obstacle_env
        stages = [
            ("base", "PandaGraspAnyObject", {}),
            ("redundancy", "PandaGraspAnyObject", {"joint_limits": 1.0}),
            ("smoothing", "PandaGraspAnyObject", {"joint_limits": 1.0, "smoothness": 4.0}),
            ("obstacles", obstacle_env, {"joint_limits": 1.0, "smoothness": 0.5, "collision": 5.0}),
        ]
        for i, (name, env, reward) in enumerate(stages):
            (run / name).mkdir(parents=True)
            config = {"index": i, "name": name, "env": env, "env_options": {"reward": reward}}
            (run / name / "stage.yaml").write_text(yaml.safe_dump(config))
        return {role: stage.name for role, stage in classify(load_run(run)).items()}

    every_role = {"base": "base", "redundancy": "redundancy", "smoothing": "smoothing", "obstacles": "obstacles"}
    assert run_with("PandaGraspObstacles") == every_role
    assert run_with("PandaGraspAnyObjectObstacles") == every_role
    # a last stage on an open table is a second smoothing stage, not an obstacle one
    assert "obstacles" not in run_with("PandaGraspAnyObject")


def test_the_next_stage_starts_where_the_last_weights_ended_not_at_the_last_logged_row(tmp_path):
    """progress.csv logs every log_every steps, so its last row falls short of the stage's end (a 6,000-step stage
    logged to 4,800): the offset is the last weights' num_timesteps and wall_seconds (last/, or final/ for select: last)."""
    import json

    run = tmp_path / "recommended"
    _stage(run, "base", 0, [(2400, 10.0, 1.0, 0.0), (4800, 20.0, 2.0, 0.5)], done=True)
    (run / "base" / "last").mkdir()
    (run / "base" / "last" / "checkpoint.json").write_text(json.dumps({"num_timesteps": 6000, "wall_seconds": 24.5}))
    _stage(run, "tuned", 1, [(2400, 5.0, 3.0, 1.0)], done=True)
    (run / "tuned" / "final" / "checkpoint.json").write_text(json.dumps({"num_timesteps": 3000, "wall_seconds": 6.0}))
    _stage(run, "third", 2, [(100, 1.0, 3.0, 1.0)], done=True)
    curves = chained_curves(load_run(run))
    (second,) = curves["recommended/tuned (ppo)"]
    assert second["_offset_steps"] == 6000 and second["_offset_wall"] == 24.5
    (third,) = curves["recommended/third (ppo)"]
    assert third["_offset_steps"] == 9000 and third["_offset_wall"] == 30.5  # tuned: select last, final/ is its last weights
