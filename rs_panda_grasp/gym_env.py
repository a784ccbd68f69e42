"""gymnasium front end: the flat 46-dim state, an 8-dim Box action in [-1, 1].

``gymnasium.make("rs_panda_grasp/PandaGraspCube-v0", **options)`` builds the robosuite task
with the same options and steps it on its lean path (``step_vector``), bypassing robosuite's
observable machinery, which the robosuite-facing ``env.step`` still serves.

Episodes are truncated at the horizon (600 steps). Success does not terminate by default
(``terminate_on_success=False``), as in the paper's fixed-length episodes.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from robosuite.environments.base import REGISTERED_ENVS

from rs_panda_grasp.tasks.base import STATE_DIM, PandaGraspEnv

NAMESPACE = "rs_panda_grasp"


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
        cls = REGISTERED_ENVS.get(task)
        if cls is None or not issubclass(cls, PandaGraspEnv):
            known = sorted(k for k, v in REGISTERED_ENVS.items() if isinstance(v, type) and issubclass(v, PandaGraspEnv))
            raise ValueError(f"unknown task {task!r}; known tasks: {', '.join(known)}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if render_mode is not None:
            options.setdefault("has_offscreen_renderer", True)
        options.setdefault("robots", "Panda")
        self.task_name = task
        self.env: PandaGraspEnv = cls(**options)
        self.render_mode = render_mode
        self.render_camera = render_camera
        self.render_width = int(render_width)
        self.render_height = int(render_height)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(STATE_DIM,), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(8,), dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.env.rng = np.random.default_rng(seed)
        self.env.reset()
        return self.env.state_vector().copy(), {"phase": "reach", "success": False}

    def step(self, action):
        return self.env.step_vector(action)

    def set_scripted_start(self, probability: float) -> None:
        """Change the reverse-curriculum probability between episodes (a training schedule's hook)."""
        if not 0.0 <= probability <= 1.0:
            raise ValueError(f"scripted_start must be a probability in [0, 1], got {probability!r}")
        self.env.scripted_start = float(probability)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        frame = self.env.sim.render(width=self.render_width, height=self.render_height, camera_name=self.render_camera)
        return np.ascontiguousarray(frame[::-1])

    def close(self):
        self.env.close()


def register_gymnasium_envs() -> list[str]:
    """Register ``rs_panda_grasp/<Task>-v0`` for every task (idempotent); returns the ids."""
    from rs_panda_grasp.tasks import TASKS

    ids = []
    for name in TASKS:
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
