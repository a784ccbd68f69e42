"""The penalty-weight curves read progress.csv's unweighted terms per step and plot every run found."""

from __future__ import annotations

import csv
from pathlib import Path

from rs_panda_grasp.penalty_curves import read_curve, write_figure


def _progress(path: Path, rows: list[tuple[int, float, float, float]]) -> None:
    path.parent.mkdir(parents=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["timesteps", "mean_length", "success_rate", "term_joint_limits", "term_smoothness"])
        for steps, length, success, limits in rows:
            w.writerow([steps, length, success, limits, -0.5 * length])


def test_term_per_step_is_the_unweighted_episode_sum_over_its_length(tmp_path):
    _progress(tmp_path / "a" / "progress.csv", [(100, 600, 0.5, -120.0), (200, 300, 1.0, -3.0)])
    curve = read_curve(tmp_path / "a" / "progress.csv", "joint_limits", "x")
    assert curve.steps == [100, 200]
    assert curve.term_per_step == [0.2, 0.01]
    assert curve.success == [0.5, 1.0]
    assert read_curve(tmp_path / "missing.csv", "joint_limits", "x") is None


def test_figure_has_a_row_per_run_found_and_nothing_without_runs(tmp_path):
    assert write_figure(tmp_path, tmp_path / "none.png") == []
    assert not (tmp_path / "none.png").exists()
    _progress(tmp_path / "recommended_weights" / "joint_limits_4" / "progress.csv", [(100, 600, 0.9, -60.0), (200, 600, 0.8, -6.0)])
    _progress(tmp_path / "recommended" / "smoothing" / "progress.csv", [(100, 600, 0.9, 0.0)])
    (tmp_path / "recommended" / "smoothing" / "stage.yaml").write_text("env_options:\n  reward: {lift_height: 2.0, smoothness: 2.0}\n")
    lines = write_figure(tmp_path, tmp_path / "out" / "weights.png")
    assert (tmp_path / "out" / "weights.png").stat().st_size > 0
    rows = lines[2:]
    assert len(rows) == 2
    assert rows[0].startswith("| joint_limits | weight 4 | 200 | 0.100 -> 0.010 | 0.90 -> 0.80 |")
    assert rows[1].startswith("| smoothness | weight 2 (recommended stage) | 100 | 0.500 -> 0.500 |")  # the stage's own weight
