"""Where a run ran: the environment record of a stage and of evaluate's JSON, and how two compare."""

from __future__ import annotations

import json
import shutil
import subprocess
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

import rs_panda_grasp
from rs_panda_grasp import provenance
from rs_panda_grasp.evaluate import main as evaluate_main
from rs_panda_grasp.provenance import differences, record_environment, software_environment

REPO = Path(rs_panda_grasp.__file__).resolve().parent.parent


def test_environment_names_this_process_versions_and_cpu():
    env = software_environment()
    assert env["packages"]["numpy"] == metadata.version("numpy") == np.__version__
    assert env["packages"]["torch"] == metadata.version("torch")
    assert env["packages"]["mujoco"] == metadata.version("mujoco")
    assert env["python"].count(".") == 2 and env["cpu"] and env["cpu_count"] >= 1
    assert set(env["simd"]) <= set(provenance.SIMD_FLAGS)
    json.dumps(env)  # JSON-ready as it is


def test_code_version_is_the_checkout_commit_and_says_when_modified(tmp_path, monkeypatch):
    head = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True)
    if head.returncode != 0:
        pytest.skip("the package is not in a git checkout here")
    code = provenance.code_version()
    assert code["commit"] == head.stdout.strip()
    dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--", "rs_panda_grasp"], capture_output=True, text=True)
    assert code["modified"] == bool(dirty.stdout.strip())
    # a copy of the package outside any checkout (as a wheel install) has no commit to name
    outside = tmp_path / "site" / "rs_panda_grasp"
    outside.mkdir(parents=True)
    (outside / "__init__.py").write_text("")
    monkeypatch.setattr(provenance, "__file__", str(outside / "provenance.py"))
    assert provenance.code_version() is None


def test_differences_name_what_changes_the_numbers_and_ignore_the_rest():
    env = software_environment()
    assert differences(env, env) == []
    other = json.loads(json.dumps(env))
    other["platform"] = "another kernel"  # information only
    other["cpu_count"] = 64
    assert differences(env, other) == []
    other["packages"]["torch"] = "0.0.1"
    other["packages"].pop("numpy")
    other["simd"] = ["avx512f"]
    other["code"] = {"commit": "0123456789abcdef", "modified": True}
    found = differences(env, other)
    assert f"torch {env['packages']['torch']} -> 0.0.1" in found
    assert f"numpy {env['packages']['numpy']} -> absent" in found
    assert any(f.startswith("simd ") and "avx512f" in f for f in found)
    assert any(f.startswith("code ") and f.endswith("-> 0123456789 (modified)") for f in found)


def test_record_environment_appends_one_session_per_start_and_reports_a_changed_one(tmp_path, monkeypatch):
    assert record_environment(tmp_path, 0) == []
    assert record_environment(tmp_path, 200) == []  # resumed in the same environment
    sessions = json.loads((tmp_path / "environment.json").read_text())["sessions"]
    assert [s["from_step"] for s in sessions] == [0, 200]
    assert sessions[0]["packages"] == software_environment()["packages"]
    real = provenance.package_versions
    monkeypatch.setattr(provenance, "package_versions", lambda: {**real(), "torch": "9.9.9"})
    changed = record_environment(tmp_path, 400)
    assert changed == [f"torch {real()['torch']} -> 9.9.9"]
    assert len(json.loads((tmp_path / "environment.json").read_text())["sessions"]) == 3


def test_evaluate_json_records_the_environment(tmp_path):
    out = tmp_path / "eval.json"
    assert evaluate_main(["zero", "--episodes", "1", "--workers", "1", "--json", str(out), "--env-option", "horizon=20"]) == 0
    result = json.loads(out.read_text())
    assert result["environment"]["packages"]["mujoco"] == metadata.version("mujoco")
    assert result["episodes"] == 1


def test_cli_compares_a_stage_with_this_environment(tmp_path, capsys):
    same, bare = tmp_path / "same", tmp_path / "bare"
    same.mkdir()
    bare.mkdir()
    record_environment(same, 0)
    assert provenance.main([str(same)]) == 0
    assert f"{same}: the environment it began training in" in capsys.readouterr().out
    assert provenance.main([str(bare)]) == 2
    assert "no environment.json" in capsys.readouterr().err
    assert provenance.main([str(tmp_path / "absent")]) == 2
    assert f"{tmp_path / 'absent'}: no such stage folder" in capsys.readouterr().err


def test_a_stage_resumed_in_another_environment_says_what_changed(tmp_path, capsys):
    from rs_panda_grasp.curriculum import main as curriculum_main

    config = {
        "run": "moved",
        "defaults": {"env_options": {"horizon": 50}, "n_envs": 2, "checkpoint_every": 100, "log_every": 100, "eval_episodes": 1,
                     "ppo": {"rollout_steps": 100, "batch_size": 50, "n_epochs": 1}},
        "stages": [{"name": "base", "timesteps": 200}],
    }
    path = tmp_path / "moved.yaml"
    path.write_text(json.dumps(config))  # YAML's superset
    runs = tmp_path / "runs"
    assert curriculum_main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    stage = runs / "moved" / "base"
    # as if it had begun on another machine's torch, and been stopped after its first checkpoint
    record = json.loads((stage / "environment.json").read_text())
    record["sessions"][0]["packages"]["torch"] = "0.0.1"
    (stage / "environment.json").write_text(json.dumps(record))
    for name in ("DONE", "eval.json"):
        (stage / name).unlink()
    for folder in ("final", "last"):
        if (stage / folder).exists():
            shutil.rmtree(stage / folder)
    capsys.readouterr()
    assert curriculum_main([str(path), "--runs-dir", str(runs), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "resuming from checkpoints/step_100 (100 of 200 steps)" in out
    assert f"note: another software environment than the stage began in (torch 0.0.1 -> {metadata.version('torch')})" in out
    assert [s["from_step"] for s in json.loads((stage / "environment.json").read_text())["sessions"]] == [0, 100]


@pytest.mark.parametrize("text, wrong", [
    ("{bad", "not JSON"),
    ("[1, 2]", "expected an object with a non-empty 'sessions' list, found a JSON list"),
    ('{"runs": []}', "found keys ['runs']"),
    ('{"sessions": []}', "non-empty 'sessions' list"),
    ('{"sessions": [3]}', "sessions[0] is a JSON int, not an object"),
    ('{"sessions": [{"python": "3.11"}]}', "sessions[0] lacks cpu, simd, packages, code"),
])
def test_a_damaged_environment_json_is_one_line_naming_the_file(tmp_path, capsys, text, wrong):
    stage = tmp_path / "stage"
    stage.mkdir()
    (stage / "environment.json").write_text(text)
    assert provenance.main([str(stage)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"{stage / 'environment.json'}: ") and wrong in err
    with pytest.raises(provenance.EnvironmentFileError, match="environment.json"):  # and a resume says the same, not a KeyError
        record_environment(stage, 100)
    assert (stage / "environment.json").read_text() == text  # the damaged record is left as it was


def test_a_run_folder_is_told_apart_from_a_stage_and_its_stages_listed(tmp_path, capsys):
    run = tmp_path / "run"
    for stage in ("base", "tuned", "seed_1/base"):
        (run / stage).mkdir(parents=True)
        (run / stage / "stage.yaml").write_text("env: PandaGraspCube\n")
    assert provenance.main([str(run)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"{run}: a run folder, not a stage; give one of its stages: {run / 'base'}, {run / 'tuned'}, {run / 'seed_1/base'}"
    assert provenance.main([str(run / "base")]) == 2  # a stage of before the records: still said so
    assert "no environment.json (trained before" in capsys.readouterr().err
