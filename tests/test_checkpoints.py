"""Evaluation, report and video on small checkpoints trained here (never shipped ones)."""

from __future__ import annotations

import json
import re
import shutil

import gymnasium as gym
import imageio.v3 as iio
import numpy as np
import pytest
import yaml
from stable_baselines3 import PPO

from rs_panda_grasp.curriculum import main as curriculum
from rs_panda_grasp.evaluate import evaluate, main as evaluate_main
from rs_panda_grasp.export import main as export_main
from rs_panda_grasp.policies import CheckpointPolicy
from rs_panda_grasp.report import build_report, classify, load_run
from rs_panda_grasp.video import record

DEFAULTS = {
    "env_options": {"horizon": 40},
    "n_envs": 2,
    "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
    "checkpoint_every": 80,
    "log_every": 80,
    "eval_episodes": 1,
}
CURRICULUM = {
    "run": "mini",
    "defaults": DEFAULTS,
    "stages": [
        {"name": "base", "timesteps": 160},
        {"name": "redundancy", "start_from": "base", "timesteps": 80, "env_options": {"reward": {"joint_limits": 1.0}}},
        {"name": "smoothing", "start_from": "redundancy", "timesteps": 80,
         "env_options": {"reward": {"joint_limits": 1.0, "smoothness": 1.0}}},
        {"name": "obstacles", "start_from": "smoothing", "timesteps": 80, "env": "PandaGraspObstacles",
         "env_options": {"reward": {"joint_limits": 1.0, "smoothness": 1.0, "collision": 5.0}}},
    ],
}


@pytest.fixture(scope="module")
def mini_runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mini")
    config = folder / "mini.yaml"
    config.write_text(yaml.safe_dump(CURRICULUM))
    runs = folder / "runs"
    assert curriculum([str(config), "--runs-dir", str(runs), "--no-progress"]) == 0
    adapt = {"run": "mini_adapt_offset10", "defaults": DEFAULTS,
             "stages": [{"name": "offset10", "start_from": str(runs / "mini" / "base"), "timesteps": 80,
                         "env_options": {"object_offset": [0.0, 0.1]}}]}
    config = folder / "adapt.yaml"
    config.write_text(yaml.safe_dump(adapt))
    assert curriculum([str(config), "--runs-dir", str(runs), "--no-progress"]) == 0
    return runs


def test_evaluate_json_fields_and_ranges(mini_runs, tmp_path):
    out = tmp_path / "eval.json"
    assert evaluate_main([str(mini_runs / "mini" / "base"), "--episodes", "3", "--workers", "2", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["env"] == "PandaGraspCube" and result["env_options"]["horizon"] == 40  # the checkpoint's own env
    assert result["episodes"] == 3 and len(result["per_episode"]) == 3
    assert all(e["steps"] == 40 for e in result["per_episode"])
    assert 0.0 <= result["success_rate"] <= 1.0
    lo, hi = result["success_rate_ci95"]
    assert 0.0 <= lo <= result["success_rate"] <= hi <= 1.0
    assert 0.0 <= result["joint_limit_step_percent"] <= 100.0
    assert result["mean_abs_qacc"] > 0 and result["torque_smoothness"] > 0
    assert np.isfinite(result["mean_return"])
    # same seeds, one worker: identical per-episode results (deterministic policy)
    again = evaluate(str(mini_runs / "mini" / "base"), episodes=3, workers=1)
    assert [e["return"] for e in again["per_episode"]] == pytest.approx([e["return"] for e in result["per_episode"]])


RANDOMISED = {"horizon": 60, "object_xy_range": [0.05, 0.05], "joint_noise": 0.02}


def test_checkpoint_evaluation_on_a_randomised_env_depends_on_the_seeds_not_the_workers(mini_runs):
    policy = str(mini_runs / "mini" / "base")
    one = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=7, workers=1)
    two = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=7, workers=2)
    assert one["workers"] == 1 and two["workers"] == 2
    assert [e["seed"] for e in one["per_episode"]] == [7, 8, 9, 10]
    assert one["per_episode"] == two["per_episode"]  # every metric of every episode, exactly
    assert one["distinct_starts"] == 4  # object and joints drawn anew per episode
    other = evaluate(policy, "PandaGraspCube", RANDOMISED, episodes=4, seed=8, workers=2)
    assert other["per_episode"][:3] == one["per_episode"][1:]  # episode i is a function of seed + i alone
    assert other["per_episode"][3]["start"] not in {e["start"] for e in one["per_episode"]}
    assert other["per_episode"][3]["return"] not in {e["return"] for e in one["per_episode"]}


def test_mismatched_or_incomplete_checkpoints_are_clear_errors(mini_runs, tmp_path, capsys):
    stage = tmp_path / "stage"
    shutil.copytree(mini_runs / "mini" / "base", stage)
    (stage / "final" / "vecnormalize.pkl").unlink()
    with pytest.raises(ValueError, match="no vecnormalize.pkl"):
        CheckpointPolicy(stage / "final")
    other = PPO("MlpPolicy", gym.make("Pendulum-v1"), n_steps=64, batch_size=32)
    other.save(stage / "final" / "model.zip")
    shutil.copy(mini_runs / "mini" / "base" / "final" / "vecnormalize.pkl", stage / "final" / "vecnormalize.pkl")
    with pytest.raises(ValueError, match=r"observations of shape \(3,\)"):
        CheckpointPolicy(stage / "final")
    assert evaluate_main([str(stage / "final")]) == 2
    assert "shape (3,)" in capsys.readouterr().err
    records = tmp_path / "records"  # a run's records without its weights, as docs/results/ ships them
    records.mkdir()
    for name in ("stage.yaml", "progress.csv", "eval.json"):
        shutil.copy(mini_runs / "mini" / "base" / name, records / name)
    assert evaluate_main([str(records)]) == 2
    assert "a stage folder without weights: no final/model.zip" in capsys.readouterr().err


@pytest.mark.parametrize("damage, message", [
    ("final/vecnormalize.pkl", "final/vecnormalize.pkl: cannot be loaded as SB3 VecNormalize statistics (UnpicklingError"),
    ("final/model.zip", "final/model.zip: cannot be loaded as a ppo model"),
    ("stage.yaml", "stage.yaml: not readable YAML"),
])
def test_a_damaged_checkpoint_file_is_named_in_one_line(mini_runs, tmp_path, capsys, damage, message):
    stage = tmp_path / "base"
    shutil.copytree(mini_runs / "mini" / "base", stage)
    (stage / damage).write_text("a: [\x00 not what it should be")
    for tool in (evaluate_main, export_main):
        argv = [str(stage), "--episodes", "1"] if tool is evaluate_main else [str(stage), "-o", str(tmp_path / "p.onnx")]
        assert tool(argv) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and message in err, err
    assert not (tmp_path / "p.onnx").exists()


def test_report_has_tables_figures_and_lists_missing(mini_runs, tmp_path):
    with pytest.raises(ValueError, match="workers must be >= 1"):  # before any evaluation or figure
        build_report(mini_runs / "mini", episodes=1, workers=0)
    with pytest.raises(FileNotFoundError, match="--runs-root .* is not a folder"):
        build_report(mini_runs / "mini", runs_root=tmp_path / "nowhere", episodes=1, workers=1)
    (tmp_path / "afile").write_text("")
    with pytest.raises(FileNotFoundError, match="afile is a file, not a folder"):
        build_report(tmp_path / "afile", episodes=1, workers=1)
    with pytest.raises(ValueError, match=r"mini/base is a stage folder; give its run folder, .*mini$"):
        build_report(mini_runs / "mini" / "base", episodes=1, workers=1)
    with pytest.raises(ValueError, match=r"--out: .* is a file, not a folder"):
        build_report(mini_runs / "mini", episodes=1, workers=1, out=tmp_path / "afile")
    assert not (mini_runs / "mini" / "report").exists()
    run = load_run(mini_runs / "mini")
    assert set(classify(run)) == {"base", "redundancy", "smoothing", "obstacles"}
    report = build_report(mini_runs / "mini", episodes=1, workers=1, out=tmp_path / "look")  # beside, not in, the run
    assert report == tmp_path / "look" / "REPORT.md" and not (mini_runs / "mini" / "REPORT.md").exists()
    text = report.read_text()
    for heading in ("Table 1", "Table 2", "Table 3", "Fig. 7", "Figs. 8-9", "Learning curves", "One-shot", "Penalty weights"):
        assert heading in text
    row = next(line for line in text.splitlines() if line.startswith("| PandaGraspSmallCube |"))
    assert row.endswith("| 10/10 |") and row.count("(1 episode)") == 2  # nominal +-1 cm and R cells
    assert "| R: +-8 cm x +-8 cm and 2% joint noise |" in text and "seeds 424242-424242" in text
    assert "| cube +10 cm | " in text and "| cube +10 cm | missing" not in text  # the sibling adapt run is used
    assert "| cube +20 cm | missing | missing" in text  # never filled in
    assert re.search(r"`limit_exit` .* spends \d+\.\d% of steps in it", text)  # Fig. 7's floor, measured
    assert re.search(r"\| redundancy-tuned \| [^|]+ \| \d+\.\d% \| \d+\.\d% \(\d+\) \|", text)  # the band, and its re-entries
    # the obstacle stage is scored on R (the task kept), on the paper's scene and on any object with the cylinders
    assert sum(line.startswith("| obstacle-tuned | ") for line in text.splitlines()) == 3
    assert "any of the four objects on R with the two cylinders around it" in text
    figures = tmp_path / "look" / "report"
    assert not (mini_runs / "mini" / "report").exists()
    for name in ("fig7_joint_limits.png", "fig8_torques.png", "fig9_joint_velocities.png", "curves_steps.png", "curves_wall.png"):
        image = iio.imread(figures / name)
        assert image.shape[0] > 100 and image.std() > 1, name
    missing = json.loads((figures / "missing.json").read_text())
    assert any("offset20" in m for m in missing) and any("one-shot" in m for m in missing)
    assert any("penalty-weight runs" in m for m in missing)
    assert not any("Fig. 7" in m for m in missing)


def test_video_of_a_checkpoint(offscreen_gl, mini_runs, tmp_path):
    policy = CheckpointPolicy(mini_runs / "mini" / "smoothing")
    out = tmp_path / "policy.mp4"
    result = record(policy.env_name, policy, out, policy.env_options, width=128, height=96, frame_skip=4)
    frames = iio.imread(out)
    assert result["frames"] == frames.shape[0] == 11  # 40 steps: every 4th (0..36), then the last (39)
    assert frames.shape[1:] == (96, 128, 3) and frames.std() > 10


def test_report_compares_a_one_shot_sibling_and_plots_penalty_weights(mini_runs, tmp_path):
    runs = tmp_path / "runs"
    shutil.copytree(mini_runs, runs)
    shutil.copytree(runs / "mini" / "obstacles", runs / "mini_one_shot" / "all_penalties")
    shutil.copytree(runs / "mini" / "base", runs / "mini_one_shot_randomised" / "all_penalties")
    shutil.copytree(runs / "mini" / "obstacles", runs / "other_one_shot" / "all_penalties")  # not this run's: left out
    shutil.copytree(runs / "mini" / "redundancy", runs / "recommended_weights" / "joint_limits_4")
    text = build_report(runs / "mini", episodes=1, workers=1).read_text()
    section = text[text.index("## One-shot"):text.index("## Penalty weights")]
    # every one-shot run of this run, on the paper's scene and on any object on R with the cylinders
    for name, trained_on in (("mini_one_shot", "`PandaGraspObstacles`, fixed object spot, 0% joint noise; 80 PPO steps after 0 DAgger episodes"),
                             ("mini_one_shot_randomised", "`PandaGraspCube`, fixed object spot, 0% joint noise; 160 PPO steps after 0 DAgger episodes")):
        rows = [line for line in section.splitlines() if line.startswith(f"| one-shot (`{name}`) |")]
        assert len(rows) == 2, name
        for row in rows:  # trained on, success, collision episodes of 1, band, qacc, smoothness
            assert row.count("|") == 8 and "/1 |" in row and f"| {trained_on} |" in row and "missing" not in row
    assert "other_one_shot" not in section
    chain = "| curriculum's final stage | `PandaGraspObstacles`, fixed object spot, 0% joint noise; 4 stages, 400 PPO steps after 0 DAgger episodes |"
    assert sum(line.startswith(chain) for line in section.splitlines()) == 2
    assert "Obstacle scene with 2% joint noise, 1 episodes" in section
    assert "Any of the four objects on R with the two cylinders around it, 1 episodes" in section
    assert "| joint_limits | weight 4 |" in text
    assert iio.imread(runs / "mini" / "report" / "penalty_weights.png").std() > 1
    missing = json.loads((runs / "mini" / "report" / "missing.json").read_text())
    assert not any("one-shot" in m or "penalty-weight" in m for m in missing)
