"""Tasks defined outside the package reach gymnasium, every command line and its worker processes (plugins.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from rs_panda_grasp.plugins import MODULES_ENV

USER_TASK = textwrap.dedent('''
    from robosuite.models.objects import BoxObject

    from rs_panda_grasp.tasks.base import PandaGraspEnv


    class PandaGraspFlatBox(PandaGraspEnv):
        """A user's object family: a 5 x 5 x 3 cm box."""

        description = "a user's 5 x 5 x 3 cm box"

        def _make_object(self):
            return BoxObject(name="object", size=[0.025, 0.025, 0.015], rgba=[0.9, 0.6, 0.1, 1.0], density=500.0)
''')


def _run(args: list[str], cwd, modules: str) -> subprocess.CompletedProcess:
    env = {**os.environ, MODULES_ENV: modules, "OMP_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=900)


def test_a_users_task_module_is_found_by_gymnasium_and_by_evaluate_with_workers(tmp_path):
    (tmp_path / "my_tasks.py").write_text(USER_TASK)
    made = _run(["-c", "import gymnasium, rs_panda_grasp; env = gymnasium.make('rs_panda_grasp/PandaGraspFlatBox-v0'); "
                       "obs, _ = env.reset(seed=0); print(obs.shape)"], tmp_path, "my_tasks")
    assert made.returncode == 0 and made.stdout.strip() == "(46,)", made.stderr
    out = tmp_path / "eval.json"
    run = _run(["-m", "rs_panda_grasp.evaluate", "scripted", "--env", "PandaGraspFlatBox", "--episodes", "2", "--workers", "2",
                "--env-option", "horizon=60", "--json", str(out)], tmp_path, "my_tasks")
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["env"] == "PandaGraspFlatBox" and result["workers"] == 2 and len(result["per_episode"]) == 2


def test_a_listed_module_that_fails_names_itself(tmp_path):
    run = _run(["-m", "rs_panda_grasp.evaluate", "scripted", "--episodes", "1"], tmp_path, "no_such_task_module")
    assert run.returncode != 0
    assert f"task module 'no_such_task_module' (from ${MODULES_ENV}) failed to import: ModuleNotFoundError" in run.stderr


@pytest.mark.parametrize("modules", ["", " , "])
def test_an_empty_list_loads_nothing(modules, monkeypatch):
    from rs_panda_grasp.plugins import listed_modules

    monkeypatch.setenv(MODULES_ENV, modules)
    assert [m for m, where in listed_modules() if where == f"${MODULES_ENV}"] == []
