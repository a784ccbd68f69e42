"""A two-seed sweep of a tiny curriculum on a local Ray: layout, skip on rerun, aggregate, bad config."""

from __future__ import annotations

import json
import socket
import time

import pytest
import yaml

from rs_panda_grasp.sweep import address_problem, main, mean_interval

TINY = {
    "run": "sweepy",
    "defaults": {"env_options": {"horizon": 40, "object_xy_range": [0.02, 0.02]}, "n_envs": 2,
                 "ppo": {"rollout_steps": 80, "batch_size": 40, "n_epochs": 1},
                 "checkpoint_every": 80, "log_every": 80, "eval_episodes": 2},
    "stages": [{"name": "base", "timesteps": 160}, {"name": "tuned", "start_from": "base", "timesteps": 80,
                                                    "env_options": {"reward": {"joint_limits": 1.0}}}],
}


def test_two_seed_sweep_on_local_ray(tmp_path, capsys):
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    runs = tmp_path / "runs"
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(runs), "--cpus-per-trial", "1"]) == 0
    for seed in (0, 1):
        for stage in ("base", "tuned"):
            folder = runs / "sweepy" / f"seed_{seed}" / stage
            assert (folder / "DONE").is_file() and (folder / "final" / "model.zip").is_file()
            assert yaml.safe_load((folder / "stage.yaml").read_text())["seed"] == seed
    agg = json.loads((runs / "sweepy" / "aggregate.json").read_text())
    assert set(agg["stages"]) == {"base", "tuned"} and set(agg["stages"]["base"]["success_rate"]) == {"0", "1"}
    assert "| base |" in (runs / "sweepy" / "aggregate.md").read_text()
    capsys.readouterr()
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(runs)]) == 0  # nothing left: Ray not even started
    out = capsys.readouterr().out
    assert "seed 0: every stage done, skipping" in out and "seed 1: every stage done, skipping" in out
    assert main([str(config), "--seeds", "1", "--runs-dir", str(runs)]) == 0  # a sweep of one seed keeps the other's rows
    agg = json.loads((runs / "sweepy" / "aggregate.json").read_text())
    assert agg["seeds"] == [0, 1] and set(agg["stages"]["tuned"]["success_rate"]) == {"0", "1"}


def test_bad_config_is_rejected_before_ray_starts(tmp_path, capsys):
    bad = {**TINY, "defaults": {**TINY["defaults"], "n_envs": "two"}}
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump(bad))
    assert main([str(config), "--seeds", "0", "1", "--runs-dir", str(tmp_path / "runs")]) == 2
    assert "n_envs" in capsys.readouterr().err and not (tmp_path / "runs").exists()
    assert main([str(config), "--seeds", "1", "1"]) == 2
    # --stages without its start stage's final policy: refused before Ray, as the curriculum runner refuses it
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    capsys.readouterr()
    assert main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs"), "--stages", "tuned"]) == 2
    assert "stages[1].start_from: stage 'base' is not run here" in capsys.readouterr().err
    assert not (tmp_path / "runs").exists()


def test_mean_interval():
    mean, lo, hi = mean_interval([0.9, 1.0])
    assert mean == pytest.approx(0.95) and lo < 0.95 < hi == 1.0
    assert mean_interval([1.0, 1.0, 1.0])[1:] == (1.0, 1.0)


def test_ctrl_c_checkpoints_each_running_seed_and_the_rerun_resumes(tmp_path):
    """A terminal's Ctrl-C never reaches Ray's workers (their own process groups): the sweep cancels each
    running seed gently, so its stage saves a checkpoint as the curriculum runner's Ctrl-C does; exit 130,
    one line of advice, no traceback; the rerun resumes from that checkpoint."""
    import os
    import signal
    import subprocess
    import sys
    import time

    config = {**TINY, "run": "stopped", "defaults": {**TINY["defaults"], "checkpoint_every": 1_000_000, "log_every": 80},
              "stages": [{"name": "base", "timesteps": 4000}]}
    path = tmp_path / "stopped.yaml"
    path.write_text(yaml.safe_dump(config))
    runs = tmp_path / "runs"
    stage = runs / "stopped" / "seed_3" / "base"
    cmd = [sys.executable, "-m", "rs_panda_grasp.sweep", str(path), "--seeds", "3", "--runs-dir", str(runs)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 600
        while not ((stage / "progress.csv").is_file() and len((stage / "progress.csv").read_text().splitlines()) > 3):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()[0] if proc.poll() is not None else "timeout"
            time.sleep(0.5)
        os.killpg(proc.pid, signal.SIGINT)
        out, _ = proc.communicate(timeout=600)
    finally:
        proc.kill()
    assert proc.returncode == 130, out
    assert "Traceback" not in out and "rerun the same command to resume each seed" in out, out
    saved = sorted(int(p.name[5:]) for p in (stage / "checkpoints").glob("step_*"))
    assert saved and 0 < saved[-1] < 4000, saved
    assert main([str(path), "--seeds", "3", "--runs-dir", str(runs), "--no-aggregate"]) == 0
    assert json.loads((stage / "final" / "checkpoint.json").read_text())["num_timesteps"] == 4000


def test_failure_lines_name_the_error_even_without_a_message():
    from rs_panda_grasp.sweep import failure_line

    class Crashed(Exception):
        cause = None

    assert failure_line(Crashed("worker died\nmore detail")) == "Crashed: worker died"
    wrapped = Crashed("ray's wrapper")
    wrapped.cause = AssertionError()
    assert failure_line(wrapped) == "AssertionError"


def test_more_cpus_per_seed_than_the_machine_has_is_refused(tmp_path, capsys):
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    assert main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs"), "--cpus-per-trial", "999"]) == 2
    assert "--cpus-per-trial 999: this machine's Ray has" in capsys.readouterr().err


def _free_port() -> int:
    """A port nothing listens on (bound, then released)."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_a_dead_address_is_refused_in_seconds_before_ray_starts(tmp_path, capsys, monkeypatch):
    """Ray would retry a dead GCS address for minutes; the sweep tries a TCP connect first and refuses in one line."""
    import ray

    monkeypatch.setattr(ray, "init", lambda *a, **k: pytest.fail("ray.init ran for a dead address"))
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump(TINY))
    port = _free_port()
    for address in (f"127.0.0.1:{port}", f"ray://127.0.0.1:{port}"):
        t0 = time.monotonic()
        assert main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs"), "--address", address]) == 2
        assert time.monotonic() - t0 < 10
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and f"nothing answers at 127.0.0.1:{port}" in err and address in err
    assert not (tmp_path / "runs").exists()


def test_address_forms():
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        port = server.getsockname()[1]
        assert address_problem(f"127.0.0.1:{port}") is None and address_problem(f"ray://127.0.0.1:{port}") is None
    assert address_problem("auto") is None and address_problem("local") is None  # Ray finds these itself
    assert "expected host:port" in address_problem("localhost")
    assert "is not a number" in address_problem("127.0.0.1:six")
    assert "not in 1-65535" in address_problem("127.0.0.1:70000")
    assert "nothing answers at 127.0.0.1:10001" in address_problem("ray://127.0.0.1") or _port_in_use(10001)


def _port_in_use(port: int) -> bool:
    with socket.socket() as probe:
        return probe.connect_ex(("127.0.0.1", port)) == 0


def test_a_missing_cuda_device_is_refused_here_but_left_to_a_cluster_workers(tmp_path, capsys, monkeypatch):
    import ray
    import torch

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    config = tmp_path / "sweepy.yaml"
    config.write_text(yaml.safe_dump({**TINY, "defaults": {**TINY["defaults"], "device": "cuda"}}))
    assert main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs")]) == 2
    assert "defaults.device: 'cuda' is not available here" in capsys.readouterr().err

    class Reached(Exception):
        pass

    def init(*args, **kwargs):
        raise Reached(kwargs.get("address"))

    monkeypatch.setattr(ray, "init", init)
    with socket.socket() as cluster:  # something answers at the address: the GPU cluster, as far as the sweep can tell
        cluster.bind(("127.0.0.1", 0))
        cluster.listen()
        address = f"127.0.0.1:{cluster.getsockname()[1]}"
        with pytest.raises(Reached, match=address):
            main([str(config), "--seeds", "0", "--runs-dir", str(tmp_path / "runs"), "--address", address])
