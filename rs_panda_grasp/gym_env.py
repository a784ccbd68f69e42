"""gymnasium front end: the flat 46-dim state, an 8-dim Box action in [-1, 1].

``gymnasium.make("rs_panda_grasp/PandaGraspCube-v0", **options)`` builds the robosuite task
with the same options and steps it on its lean path (``step_vector``), bypassing robosuite's
observable machinery, which the robosuite-facing ``env.step`` still serves.

Episodes are truncated at the horizon (600 steps). Success does not terminate by default
(``terminate_on_success=False``), as in the paper's fixed-length episodes.

The front end adds two training devices to the task, which itself knows nothing of them: the
scripted warm start (options ``scripted_start`` and ``scripted_start_steps``,
:class:`ScriptedWarmStart`) and sensing errors on the observation (option ``observation_errors``,
e.g. ``{object_position_bias: 0.01}``: a camera's calibration offset drawn per episode, the
perturbations of :mod:`rs_panda_grasp.perturbations` that change only what the policy reads; the
reward, success and the DAgger teacher read the true state). A task built by :func:`make_task`
(evaluation, video) starts at its own initial state and is observed without errors; evaluation
adds them with ``--perturb``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from rs_panda_grasp.perturbations import STREAM, ObservationErrors, Perturbations
from rs_panda_grasp.plugins import PLUGIN_HINT
from rs_panda_grasp.rollout import reset_episode
from rs_panda_grasp.tasks import registered_tasks
from rs_panda_grasp.tasks.base import ACTION_DIM, STATE_DIM, PandaGraspEnv

NAMESPACE = "rs_panda_grasp"
#: Options of the front end, not of the task: the scripted warm start ...
WARM_START_OPTIONS = ("scripted_start", "scripted_start_steps")
#: ... and the sensing errors training adds to the observation.
OBSERVATION_ERRORS_OPTION = "observation_errors"
FRONT_END_OPTIONS = (*WARM_START_OPTIONS, OBSERVATION_ERRORS_OPTION)


@dataclass
class ScriptedWarmStart:
    """A reverse curriculum for learning: with probability ``probability`` an episode starts where the
    scripted grasp (:mod:`rs_panda_grasp.scripted`) has brought the scene after k steps, k drawn
    uniformly from ``steps`` (inclusive); the episode then runs its full horizon from there.

    Draws come from the task's own generator right after its reset (a uniform for the coin, an
    integer for k), so a seeded episode is the same wherever it runs.
    """

    probability: float = 0.0
    steps: tuple[int, int] = (0, 400)

    def __post_init__(self) -> None:
        p = self.probability
        if not (isinstance(p, (int, float)) and 0.0 <= p <= 1.0):
            raise ValueError(f"scripted_start must be a probability in [0, 1], got {p!r}")
        steps = tuple(self.steps)
        if len(steps) != 2 or not all(isinstance(k, int) and k >= 0 for k in steps) or steps[0] > steps[1]:
            raise ValueError(f"scripted_start_steps must be [min, max] non-negative integers, got {self.steps!r}")
        self.probability = float(p)
        self.steps = steps

    def __call__(self, task: PandaGraspEnv) -> int:
        """After ``task.reset()``: maybe run the script; returns the number of scripted steps taken."""
        if not (self.probability > 0.0 and task.rng.uniform() < self.probability):
            return 0
        from rs_panda_grasp.scripted import ScriptedGrasp

        k = int(task.rng.integers(self.steps[0], self.steps[1] + 1))
        script = ScriptedGrasp()
        script.reset(task)
        for _ in range(k):
            task.advance_unscored(script())
        task.start_episode_here()
        return k


def split_options(options: Mapping[str, Any]) -> tuple[dict[str, Any], ScriptedWarmStart]:
    """Env options as (the task's options, the front end's warm start); training's observation errors are dropped."""
    task_options = {k: v for k, v in options.items() if k not in FRONT_END_OPTIONS}
    warm = ScriptedWarmStart(options.get("scripted_start", 0.0), options.get("scripted_start_steps", (0, 400)))
    return task_options, warm


def without_warm_start(options: Mapping[str, Any]) -> dict[str, Any]:
    """Env options for episodes from the task's own starts that still train on its observation errors (DAgger)."""
    return {k: v for k, v in options.items() if k not in WARM_START_OPTIONS}


def task_class(task: str) -> type[PandaGraspEnv]:
    """The registered grasp task of that name (``ValueError`` naming the known ones if none)."""
    tasks = registered_tasks()
    if task not in tasks:
        raise ValueError(f"unknown task {task!r}; known tasks: {', '.join(sorted(tasks))}{PLUGIN_HINT}")
    return tasks[task]


def make_task(task: str, options: Mapping[str, Any]) -> PandaGraspEnv:
    """The plain robosuite task from env options (front-end options such as the warm start are left out)."""
    task_options, _ = split_options(options)
    return task_class(task)(**{"robots": "Panda", **task_options})


class GraspGymEnv(gym.Env):
    """A registered robosuite grasp task as a gymnasium env."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        task: str = "PandaGraspCube",
        render_mode: str | None = None,
        render_camera: str = "frontview",
        render_width: int = 320,
        render_height: int = 240,
        **options: Any,
    ) -> None:
        cls = task_class(task)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if render_mode is not None:
            options.setdefault("has_offscreen_renderer", True)
        if options.get("use_camera_obs"):  # the images would be rendered every step and never returned
            raise ValueError("use_camera_obs: this front end returns the 46-dim state only; for camera images use "
                             "robosuite.make(task, use_camera_obs=True, ...) or render_mode='rgb_array'")
        options.setdefault("robots", "Panda")
        self.observation_errors = Perturbations.parse_observation_errors(options.get(OBSERVATION_ERRORS_OPTION))
        self._episode_errors: ObservationErrors | None = None  # drawn from the first seeded reset on
        task_options, self.warm_start = split_options(options)
        self.task_name = task
        self.env: PandaGraspEnv = cls(**task_options)
        #: Scripted steps before this episode's first step (0: it began at the task's own start).
        self.scripted_start_taken = 0
        self.render_mode = render_mode
        self.render_camera = render_camera
        self.render_width = int(render_width)
        self.render_height = int(render_height)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(STATE_DIM,), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(ACTION_DIM,), dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        reset_episode(self.env, seed)  # the task's own generator, reseeded as the rollout loop does
        self.scripted_start_taken = self.warm_start(self.env)
        obs = self.env.state_vector().copy()
        if self.observation_errors.changes_observation:
            if seed is not None or self._episode_errors is None:  # the episode's own stream, as evaluation's --perturb draws
                self._episode_errors = ObservationErrors(self.observation_errors, np.random.default_rng([STREAM, 0 if seed is None else seed]))
            self._episode_errors.start_episode()
            obs = self._episode_errors.observe(obs)
        return obs, {"phase": "reach", "success": False}

    def step(self, action):
        if self._episode_errors is None:
            return self.env.step_vector(action)
        obs, reward, terminated, truncated, info = self.env.step_vector(action)
        return self._episode_errors.observe(obs), reward, terminated, truncated, info

    @property
    def scripted_start(self) -> float:
        """The warm start's probability (option ``scripted_start``)."""
        return self.warm_start.probability

    def set_scripted_start(self, probability: float) -> None:
        """Change the reverse-curriculum probability between episodes (a training schedule's hook)."""
        self.warm_start = ScriptedWarmStart(probability, self.warm_start.steps)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        frame = self.env.sim.render(width=self.render_width, height=self.render_height, camera_name=self.render_camera)
        return np.ascontiguousarray(frame[::-1])

    def close(self):
        self.env.close()


def register_gymnasium_envs() -> list[str]:
    """Register ``rs_panda_grasp/<Task>-v0`` for every grasp task robosuite knows, the shipped ones and any
    subclass imported so far (idempotent: call it again after defining one); returns the ids."""
    from rs_panda_grasp.tasks import registered_tasks

    ids = []
    for name in sorted(registered_tasks()):
        env_id = f"{NAMESPACE}/{name}-v0"
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="rs_panda_grasp.gym_env:GraspGymEnv",
                kwargs={"task": name},
                max_episode_steps=None,
                disable_env_checker=False,
            )
        ids.append(env_id)
    return ids
