"""What a real Panda cell adds to the simulated one, for evaluation: latency, sensing errors, other objects.

    python -m rs_panda_grasp.evaluate POLICY --perturb action_delay=2 --perturb object_position_bias=0.01 ...

The paper's Tables 1-2 vary shapes, positions and initial joints. A policy carried to a robot also
meets what the simulator does not model: commands that arrive a few milliseconds late, an object
position from a camera with noise and a calibration offset, velocity readings with noise, objects
heavier or more slippery than the training ones. :class:`Perturbations` names each of these; the
observation and timing ones wrap the policy (:class:`PerturbedPolicy`, between the robot and the
policy, where a real cell puts them), the dynamics ones change the task's MuJoCo model
(:meth:`Perturbations.apply_dynamics`). The reward, success and every measurement still read the
true simulator state. The scripted grasp and the DAgger teacher read the simulator, not the
observation, so only the delay and the dynamics reach them.

Each episode's draws come from its own seed (:meth:`Perturbations.wrap`), so results reproduce
whatever the number of evaluation workers.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rs_panda_grasp.rollout import Policy
from rs_panda_grasp.tasks.base import PandaGraspEnv
from rs_panda_grasp.tasks.state import ACTION_DIM, GRIPPER, STATE_LAYOUT

_OBJECT_POS = STATE_LAYOUT["object_pos"]
_GRIP_TO_OBJECT = STATE_LAYOUT["gripper_to_object_pos"]
_JOINT_VEL = STATE_LAYOUT["joint_vel"]
#: Mixed into each episode's seed so that the perturbations' draws are their own stream, not the task's.
STREAM = 0x5E75
#: The command sent before a delayed policy's first action arrives: the arm holds still, the gripper
#: stays open (the robot at rest at q0).
HOLD_ACTION = np.zeros(ACTION_DIM)
HOLD_ACTION[GRIPPER] = -1.0


#: The perturbations that change only what the policy reads (training can add them: ``observation_errors``).
OBSERVATION_ERRORS = ("object_position_noise", "object_position_bias", "joint_velocity_noise")


@dataclass(frozen=True)
class Perturbations:
    """Evaluation-time departures from the training cell; the defaults change nothing."""

    #: Policy steps (4 ms each at 250 Hz) between the observation a policy sees and the step its action
    #: is applied in: the robot's command latency. Until the first action arrives the arm holds still.
    action_delay: int = 0
    #: Std (m) of white noise on the observed object position, drawn every step per axis: a camera's
    #: jitter. The gripper-to-object block moves with it, as a perception stack would compute it.
    object_position_noise: float = 0.0
    #: Half-width (m) of a constant offset of the observed object position, drawn per episode uniformly
    #: in [-b, b] for x and y: a camera-to-robot calibration error.
    object_position_bias: float = 0.0
    #: Std (rad/s) of white noise on the observed joint velocities (the Panda differentiates encoders).
    joint_velocity_noise: float = 0.0
    #: Factor on the mass and inertia of every object body of the scene (the 6 cm cube is 0.216 kg).
    object_mass_scale: float = 1.0
    #: Factor on the sliding friction of the object's and the fingers' geoms. MuJoCo gives a contact the
    #: larger friction of its two geoms, so scaling both scales every finger-object contact (the pads'
    #: 2.0 would otherwise mask an object made more slippery).
    grasp_friction_scale: float = 1.0

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def parse(cls, options: Mapping[str, Any] | None) -> Perturbations:
        """Check ``options`` (name -> value) before anything runs: unknown names and bad values are errors."""
        options = dict(options or {})
        unknown = sorted(set(options) - set(cls.names()))
        if unknown:
            raise ValueError(f"unknown perturbation(s) {', '.join(unknown)}; valid: {', '.join(cls.names())}")
        delay = options.get("action_delay", 0)
        if isinstance(delay, bool) or not isinstance(delay, int) or delay < 0:
            raise ValueError(f"perturbation action_delay must be a non-negative integer (policy steps), got {delay!r}")
        values: dict[str, Any] = {"action_delay": delay}
        for name in cls.names()[1:]:
            value = options.get(name, getattr(cls, name))
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"perturbation {name} must be a finite number, got {value!r}")
            scale = name.endswith("_scale")
            if (scale and value <= 0) or (not scale and value < 0):
                raise ValueError(f"perturbation {name} must be {'> 0' if scale else '>= 0'}, got {value!r}")
            values[name] = float(value)
        return cls(**values)

    def as_dict(self) -> dict[str, Any]:
        """Only what departs from the defaults (an empty dict: the training cell)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if getattr(self, f.name) != f.default}

    @classmethod
    def parse_observation_errors(cls, options: Mapping[str, Any] | None, where: str = "observation_errors") -> Perturbations:
        """Only the sensing errors (``OBSERVATION_ERRORS``), checked as :meth:`parse` checks them."""
        extra = sorted(set(options or {}) - set(OBSERVATION_ERRORS))
        if extra:
            raise ValueError(f"{where} takes only the sensing errors {', '.join(OBSERVATION_ERRORS)}, not {', '.join(extra)} "
                             "(a training cell's friction and mass are the task options grasp_friction_range, object_mass_range)")
        return cls.parse(options)

    @property
    def changes_observation(self) -> bool:
        return any(getattr(self, name) for name in OBSERVATION_ERRORS)

    @property
    def changes_dynamics(self) -> bool:
        return self.object_mass_scale != 1.0 or self.grasp_friction_scale != 1.0

    def wrap(self, policy: Policy, seed: int) -> Policy:
        """``policy`` as the perturbed cell runs it for the episode with ``seed`` (itself when nothing changes)."""
        if not (self.action_delay or self.changes_observation):
            return policy
        return PerturbedPolicy(policy, self, np.random.default_rng([STREAM, seed]))

    def check_hard_reset(self, hard_reset: bool) -> None:
        """Dynamics perturbations scale the live model, which a hard reset rebuilds from XML every episode."""
        if self.changes_dynamics and hard_reset:
            raise ValueError("dynamics perturbations need hard_reset=False: a hard reset rebuilds the model every episode")

    def apply_dynamics(self, task: PandaGraspEnv) -> None:
        """Scale the object bodies' mass and inertia and the grasp's friction in ``task``'s model, once.

        With ``hard_reset=False`` (the tasks' default) the model lives for the whole run; a hard reset
        rebuilds it from XML at every episode and would drop the change, so it is refused.
        """
        if not self.changes_dynamics:
            return
        self.check_hard_reset(task.hard_reset)
        # each composes with the task's per-episode draw (object_mass_range, grasp_friction_range)
        if self.object_mass_scale != 1.0:
            task.object_mass.scale_nominal(self.object_mass_scale)
        if self.grasp_friction_scale != 1.0:
            task.grasp_friction.scale_nominal(self.grasp_friction_scale)


class ObservationErrors:
    """One episode's sensing errors on the state a policy reads (the observation perturbations only).

    Shared by :class:`PerturbedPolicy` (evaluation: between the robot and the policy) and the gymnasium
    front end's ``observation_errors`` option (training on them). Draws come from ``rng`` in a fixed
    order: the episode's calibration offset at :meth:`start_episode`, then per step the object
    position's jitter and the joint velocities' noise.
    """

    def __init__(self, perturbations: Perturbations, rng: np.random.Generator) -> None:
        self.perturbations = perturbations
        self.rng = rng
        self.bias = np.zeros(3)

    def start_episode(self) -> None:
        p = self.perturbations
        self.bias = np.zeros(3)
        if p.object_position_bias:
            self.bias[:2] = self.rng.uniform(-p.object_position_bias, p.object_position_bias, size=2)

    def observe(self, obs: np.ndarray) -> np.ndarray:
        """The observation the policy sees: the true one with this episode's errors."""
        p = self.perturbations
        if not p.changes_observation:
            return obs
        seen = np.array(obs, dtype=np.float64)
        shift = self.bias.copy()
        if p.object_position_noise:
            shift += self.rng.normal(0.0, p.object_position_noise, size=3)
        seen[_OBJECT_POS] += shift
        seen[_GRIP_TO_OBJECT] -= shift  # grip site minus the (mis)perceived object
        if p.joint_velocity_noise:
            seen[_JOINT_VEL] += self.rng.normal(0.0, p.joint_velocity_noise, size=_JOINT_VEL.stop - _JOINT_VEL.start)
        return seen.astype(np.asarray(obs).dtype, copy=False)


class PerturbedPolicy:
    """``policy`` behind the cell's latency and sensing errors (one episode's draws from ``rng``)."""

    def __init__(self, policy: Policy, perturbations: Perturbations, rng: np.random.Generator) -> None:
        self.policy = policy
        self.perturbations = perturbations
        self.errors = ObservationErrors(perturbations, rng)
        self.name = getattr(policy, "name", type(policy).__name__)

    def reset(self, env: PandaGraspEnv) -> None:
        self.policy.reset(env)
        self.pending: deque[np.ndarray] = deque([HOLD_ACTION.copy() for _ in range(self.perturbations.action_delay)])
        self.errors.start_episode()

    def observe(self, obs: np.ndarray) -> np.ndarray:
        """The observation the policy sees: the true one with this episode's errors."""
        return self.errors.observe(obs)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        action = np.asarray(self.policy(self.observe(obs)), dtype=np.float64)
        if not self.pending:
            return action
        self.pending.append(action)
        return self.pending.popleft()
