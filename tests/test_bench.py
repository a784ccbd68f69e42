"""The benchmarks run and report what the README quotes (rates are not asserted: the machine is shared)."""

import json

import pytest

from rs_panda_grasp import bench, bench_train


def test_bench_train_rows_and_the_ppo_update_ceiling(tmp_path):
    out = tmp_path / "rows.json"
    assert bench_train.main(["--env-steps", "300", "--ppo-envs", "2", "--rollouts", "1", "--sac-envs", "--no-clip-row",
                             "--ppo-sbx", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    names = [r["row"] for r in rows]
    assert names[0].startswith("env only") and rows[0]["of_env_only"] == 1.0
    assert any(n.startswith("PPO training") for n in names) and any(n.startswith("VecEnv stack only") for n in names)
    ppo = next(r for r in rows if r["row"].startswith("PPO training"))
    assert 0.0 < ppo["of_env_only"] < 1.5 and ppo["steps_per_s"] > 0
    update = next(r for r in rows if r["row"].startswith("PPO update alone"))
    assert update["update_seconds"] > 0.0 and 0.0 < update["ceiling_of_env_only"] < 1.0
    sbx_row = next(r for r in rows if r["row"].startswith("PPO training (SBX"))
    assert sbx_row.get("error") or (sbx_row["steps_per_s"] > 0 and sbx_row["update_seconds"] > 0.0)


def test_bench_train_dagger_rows(tmp_path):
    out = tmp_path / "rows.json"
    assert bench_train.main(["--env-steps", "300", "--ppo-envs", "--sac-envs", "--dagger-workers", "1", "2",
                             "--dagger-episodes", "2", "--json", str(out)]) == 0
    rows = {r["row"]: r for r in json.loads(out.read_text())}
    one, two = rows["DAgger, recommended base stage, 1 worker process"], rows["DAgger, recommended base stage, 2 worker processes"]
    assert one["steps_per_s"] > 0 and two["steps_per_s"] > 0 and one["of_env_only"] > 0


def test_bench_gym_path_row_beside_its_own_bound():
    results = bench.run(steps=300, tasks=["PandaGraspCube"], repeats=1)
    assert results["PandaGraspCube (gym path)"] > 0 and results["PandaGraspCube (raw mj_step bound)"] > 0
    assert results["PandaGraspCube (robosuite env.step, obs dict)"] > 0 and results["stock Lift OSC_POSE"] > 0


def test_bench_train_sac_row_at_another_update_ratio(tmp_path):
    """--sac-train-freq / --sac-gradient-steps measure SAC at a ratio other than sac_base's, and the row says which."""
    out = tmp_path / "rows.json"
    assert bench_train.main(["--env-steps", "300", "--ppo-envs", "--sac-envs", "2", "--sac-options", "sb3", "--sac-steps", "200",
                             "--sac-train-freq", "2", "--sac-gradient-steps", "1", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    sac = next(r for r in rows if r["row"].startswith("SAC training"))
    assert sac["row"] == "SAC training (SB3), DummyVecEnv x2, one update per 4 env steps"
    assert sac["steps_per_s"] > 0 and 0.0 < sac["of_env_only"] < 1.5


def test_update_ratio_label_counts_updates_as_sb3_runs_them():
    """gradient_steps -1 is one update per env step collected (SB3's rollout.episode_timesteps), whatever train_freq."""
    assert bench_train.update_ratio_label(4, 1, -1) == ""
    assert bench_train.update_ratio_label(4, 8, -1) == ", one update per env step, 32 per call"
    assert bench_train.update_ratio_label(2, 2, 1) == ", one update per 4 env steps"
    assert bench_train.update_ratio_label(4, 2, 1) == ", one update per 8 env steps"
    assert bench_train.update_ratio_label(4, 4, 8) == ", one update per 2 env steps, 8 per call"
    assert bench_train.update_ratio_label(4, 1, 0) == ", no updates"


@pytest.mark.parametrize("argv, wrong", [
    (["--repeats", "0"], "--repeats"), (["--steps", "0"], "--steps"), (["--steps", "-5"], "--steps"),
    (["--json", "/"], "--json"), (["--tasks", "NoSuchTask"], "--tasks"),
])
def test_bench_refuses_bad_arguments_before_measuring(monkeypatch, capsys, argv, wrong):
    monkeypatch.setattr(bench, "run", lambda *a, **k: pytest.fail("measured before refusing the arguments"))
    with pytest.raises(SystemExit) as exit_info:
        bench.main(argv)
    assert exit_info.value.code == 2
    assert f"argument {wrong}" in capsys.readouterr().err


@pytest.mark.parametrize("argv, wrong", [
    (["--env-steps", "0"], "--env-steps"), (["--ppo-envs", "2", "0"], "--ppo-envs"), (["--rollouts", "0"], "--rollouts"),
    (["--sac-envs", "0"], "--sac-envs"), (["--subproc-envs", "-1"], "--subproc-envs"), (["--sac-steps", "0"], "--sac-steps"),
    (["--dagger-workers", "0"], "--dagger-workers"), (["--json", "/"], "--json"),
])
def test_bench_train_refuses_bad_arguments_before_any_row(monkeypatch, capsys, argv, wrong):
    monkeypatch.setattr(bench_train, "env_only_rate", lambda steps: pytest.fail("a row ran before refusing the arguments"))
    with pytest.raises(SystemExit) as exit_info:
        bench_train.main(argv)
    assert exit_info.value.code == 2
    assert f"argument {wrong}" in capsys.readouterr().err


def test_bench_json_goes_into_a_folder_it_makes(monkeypatch, tmp_path):
    monkeypatch.setattr(bench, "run", lambda steps, tasks, repeats: {"PandaGraspCube (gym path)": 900.0, "stock Lift OSC_POSE": 300.0})
    out = tmp_path / "not" / "yet" / "b.json"
    assert bench.main(["--tasks", "PandaGraspCube", "--json", str(out)]) == 0
    assert json.loads(out.read_text()) == {"PandaGraspCube (gym path)": 900.0, "stock Lift OSC_POSE": 300.0}
    assert [p.name for p in out.parent.iterdir()] == ["b.json"]  # no temporary file left beside it


def test_bench_train_json_goes_into_a_folder_it_makes(monkeypatch, tmp_path):
    monkeypatch.setattr(bench_train, "env_only_rate", lambda steps: (1000.0, 800.0))
    out = tmp_path / "missing" / "rows.json"
    assert bench_train.main(["--ppo-envs", "--sac-envs", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [r["row"] for r in rows] == ["env only, one GraspGymEnv, random actions"] and rows[0]["steps_per_s"] == 1000.0


def test_bench_train_usage_names_the_module(capsys):
    with pytest.raises(SystemExit):
        bench_train.main(["--help"])
    out = capsys.readouterr().out
    assert out.startswith("usage: python -m rs_panda_grasp.bench_train")
    assert "cProfile" in out and "SubprocVecEnv" in out


def test_bench_run_refuses_zero_repeats_before_building_anything():
    with pytest.raises(ValueError, match="repeats=0"):
        bench.run(steps=300, tasks=["NotEvenATask"], repeats=0)
