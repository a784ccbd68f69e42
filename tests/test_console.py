"""A quiet console: robosuite's start-up notes are filtered unless asked for; real warnings pass."""

from __future__ import annotations

import logging
import subprocess
import sys

from rs_panda_grasp.console import ROBOSUITE_LOGGER, RobosuiteNoiseFilter, verbose_requested


def _run(args: list[str], env_extra: dict | None = None) -> str:
    import os

    env = {k: v for k, v in os.environ.items() if k != "RS_PANDA_GRASP_VERBOSE"}
    env.update(env_extra or {})
    code = "import rs_panda_grasp, robosuite; robosuite.make('PandaGraspCube', robots='Panda'); import logging; logging.getLogger('robosuite_logs').warning('a real robosuite warning')"
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout + out.stderr


def test_startup_notes_are_filtered_and_real_warnings_pass():
    text = _run([])
    assert "No private macro file" not in text and "Loading controller configuration" not in text
    assert "robosuite_models" not in text
    assert "a real robosuite warning" in text


def test_verbose_shows_robosuite_messages():
    text = _run(["--verbose"])
    assert "No private macro file" in text and "Loading controller configuration" in text
    text = _run([], {"RS_PANDA_GRASP_VERBOSE": "1"})
    assert "Loading controller configuration" in text


def test_filter_passes_other_records(monkeypatch):
    monkeypatch.delenv("RS_PANDA_GRASP_VERBOSE", raising=False)  # verbose_requested sets it for workers
    f = RobosuiteNoiseFilter()
    make = lambda msg: logging.LogRecord(ROBOSUITE_LOGGER, logging.WARNING, __file__, 1, msg, None, None)
    assert not f.filter(make("Loading controller configuration from: x.json"))
    assert f.filter(make("Simulation unstable"))
    assert verbose_requested(["--verbose"]) is True
