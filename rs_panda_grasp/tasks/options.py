"""The task's options in one typed place: name, default, doc and check of each.

:class:`TaskOptions` holds the options every grasp task takes; :meth:`TaskOptions.parse` checks a
keyword mapping (as ``robosuite.make`` or the gymnasium front end passes it) and returns the
validated options, robosuite's own pass-through options and the subclass's extra options. A
subclass adds options with its ``_extra_option_names`` / ``_configure_extra`` hooks.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from robosuite.environments.manipulation.manipulation_env import ManipulationEnv

from rs_panda_grasp import rewards as R
from rs_panda_grasp.controllers.joint_velocity import (
    DEFAULT_FRICTION_SMOOTHING,
    DEFAULT_MAX_JOINT_VELOCITY,
    PAPER_KV,
)

#: The authors' initial joint configuration (also robosuite's Panda default).
PAPER_Q0: tuple[float, ...] = (0.0, math.pi / 16, 0.0, -math.pi / 2 - math.pi / 3, 0.0, math.pi - 0.2, math.pi / 4)
#: MuJoCo physics step (s): the paper's 500 Hz. ``deploy_check`` runs 1 ms, the Panda's 1 kHz.
PAPER_PHYSICS_TIMESTEP = 0.002
#: Policy steps an episode: 2.4 s at the 250 Hz policy rate (the paper's).
PAPER_HORIZON = 600
#: Objects must start at least this far (m) inside the table edge.
TABLE_EDGE_MARGIN = 0.05

#: Task options that set where episodes start (randomisation): the report, the sweep notes and the
#: curriculum's fine-tune note compare stages by these.
START_DISTRIBUTION_KEYS = ("object_xy_range", "joint_noise", "object_offset", "objects")


def randomises(value: Any) -> bool:
    """Whether a start-distribution option's value makes episodes differ (None, 0 and a zero range do not)."""
    return value not in (None, 0, 0.0, [0, 0], [0.0, 0.0], (0, 0), (0.0, 0.0))


#: Options of ManipulationEnv that users may still pass through (rendering, cameras, seed...).
PASSTHROUGH = frozenset(
    name
    for name in inspect.signature(ManipulationEnv.__init__).parameters
    # the task sets these itself; robosuite's initialization_noise is replaced by the task's joint_noise
    if name not in {"self", "robots", "controller_configs", "gripper_types", "base_types", "env_configuration", "initialization_noise"}
)


#: robosuite ManipulationEnv arguments these tasks fix, and what a user sets instead.
ROBOSUITE_REPLACED = {
    "initialization_noise": "fixed by the task; joint_noise (a share of each joint's range) randomises the start",
    "controller_configs": "the paper's joint-velocity law is built in; set kv, max_joint_velocity, friction_smoothing",
    "reward_shaping": "the reward is always the paper's shaped sum; set its terms' weights with reward={...}",
    "reward_scale": "set the terms' weights with reward={...}",
    "use_object_obs": "the object's state is always part of the paper's 46-dim state",
    "gripper_types": "the Panda's own hand only (the state and the law assume it)",
    "env_configuration": "one Panda only",
    "placement_initializer": "place the object with object_xy, object_offset and object_xy_range",
    "mount_types": "the Panda's default mount only",
}


@dataclass
class TaskOptions:
    """Every grasp task's options (all keyword; ``robots`` must be ``"Panda"``)."""

    #: Nominal (x, y) of the object on the table, metres, world frame (None: the task's own spot).
    object_xy: Any = None
    #: (dx, dy) metres added to the nominal position every episode: the paper's fixed displacements
    #: (+-8 cm in Table 2, +10 cm and +20 cm in Table 3).
    object_offset: Any = (0.0, 0.0)
    #: (rx, ry) metres: each episode the object starts uniformly at random in [-rx, rx] x [-ry, ry]
    #: around the (offset) nominal position.
    object_xy_range: Any = (0.0, 0.0)
    #: Initial-joint noise as a fraction of each joint's range (paper: 2%, Table 2):
    #: q_i = q0_i + u_i * joint_noise * (high_i - low_i), u_i ~ U(-1, 1) independently per joint,
    #: then clipped to stay 1e-3 rad inside the joint limits.
    joint_noise: float = 0.0
    #: (lo, hi): each episode scales the sliding friction of the objects' and the fingers' geoms by a
    #: factor drawn log-uniformly in [lo, hi], to train for a cell whose pads and objects are not the
    #: model's (the stress test's ``grasp_friction_scale`` is one such factor). Drawn after every other
    #: draw of the episode, so the starts are those without it. None: the model's friction.
    grasp_friction_range: Any = None
    #: (lo, hi): each episode scales the mass and inertia of every object body by a factor drawn
    #: log-uniformly in [lo, hi], for a cell whose objects are not the model's weight (the stress test's
    #: ``object_mass_scale`` is one such factor). Drawn after the friction's, so the starts and the friction
    #: draws are those without it. None: the model's masses.
    object_mass_range: Any = None
    #: Term name -> weight (see :mod:`rs_panda_grasp.rewards`); None: the paper's baseline.
    reward: Mapping[str, float] | None = None
    #: s in r_d = 1 - tanh(s d). 10 (the authors' code): with the paper's s = 1, r_d changes by only
    #: 0.025 between 2.5 cm and contact, so the last few centimetres of the approach (the part that
    #: decides a grasp) are barely rewarded; s = 10 gives 0.25.
    distance_scale: float = 10.0
    #: r_v counts only within this distance of the object (paper: 8 cm).
    velocity_radius: float = 0.08
    #: Grip-site distance that switches to the lift phase (paper: 2.5 cm).
    lift_switch_distance: float = 0.025
    #: Success needs the object this far above its rest height (paper: 0.1 m).
    lift_height: float = 0.1
    #: A joint is "near a limit" when min(q - low, high - q) is below this fraction of its range
    #: (paper: 15%; see ``rewards.joint_limit_proximity``).
    joint_limit_tolerance: float = 0.15
    #: Which geoms make "a finger touches the object" (contact and success): ``"pads"``, the two
    #: fingertip pads, i.e. the inner faces; or ``"fingers"``, any finger geom. With whole fingers a
    #: PPO probe learned to press the open fingers' outsides against the cube: "both fingers
    #: touching" on 402 of 600 steps with the gripper fully open and nothing lifted.
    contact_geoms: str = "pads"
    #: False: the state's object quaternion reads the object at rest, upright (x y z w = 0 0 0 1), at every
    #: step, so the policy cannot key on how the object turns in the grasp; the state stays 46-dim (checkpoints,
    #: export and deploy unchanged), and a real cell then needs the object's position only. Why: the bases
    #: trained without the screwdriver lift it far more often when their state holds its quaternion at the
    #: value of its start (docs/results/leave_one_out/quat_probe.py). True: the paper's state.
    observe_object_orientation: bool = True
    #: End the episode at the first successful step. False: the paper runs fixed 600-step episodes
    #: and reports the number of steps with success.
    terminate_on_success: bool = False
    #: Controller parameters (see the controller).
    kv: Any = PAPER_KV
    max_joint_velocity: Any = DEFAULT_MAX_JOINT_VELOCITY
    friction_smoothing: float = DEFAULT_FRICTION_SMOOTHING
    #: The lean step path, or robosuite's ``Robot.control`` path (tests compare the two).
    lean_step: bool = True
    #: MuJoCo's step, seconds; it must divide the policy interval. 0.001 runs the controller at the
    #: real Panda's 1 kHz (deploy_check).
    physics_timestep: float = PAPER_PHYSICS_TIMESTEP
    #: The robot's initial joints (the authors' q0).
    initial_qpos: Any = PAPER_Q0
    #: As in robosuite, with the paper's defaults (250 Hz policy, 600 steps) and ``hard_reset=False``.
    control_freq: float = 250
    horizon: int = PAPER_HORIZON
    hard_reset: bool = False
    has_renderer: bool = False
    has_offscreen_renderer: bool = False
    use_camera_obs: bool = False
    #: robosuite's other ManipulationEnv options, passed through (seed, cameras, render settings...).
    robosuite_kwargs: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def names(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls) if f.name != "robosuite_kwargs"]

    @classmethod
    def unknown_message(cls, task: str, unknown: list[str], valid: list[str]) -> str:
        """The refusal of unknown options; robosuite's own ones the task fixes say what replaces them."""
        fixed = [f"{name!r}: {ROBOSUITE_REPLACED[name]}" for name in unknown if name in ROBOSUITE_REPLACED]
        hint = f" ({'; '.join(fixed)})" if fixed else ""
        return f"{task}: unknown option(s) {', '.join(map(repr, unknown))}{hint}; valid options: {', '.join(valid)}"

    @classmethod
    def parse(cls, task: str, robots: Any, given: Mapping[str, Any], extra_names: tuple[str, ...],
              default_object_xy: Any, table_size: Any) -> tuple[TaskOptions, dict[str, Any]]:
        """Check ``robots`` and ``given`` (TypeError for unknown names, ValueError for bad values);
        returns the validated options and the subclass's extra options."""
        own = set(cls.names())
        unknown = sorted(set(given) - own - PASSTHROUGH - set(extra_names))
        if unknown:
            valid = sorted(own | {"robots"}) + sorted(PASSTHROUGH - own - {"robots"}) + sorted(extra_names)
            raise TypeError(cls.unknown_message(task, unknown, valid))
        robot_list = [robots] if isinstance(robots, str) else list(robots)
        if robot_list != ["Panda"]:
            raise ValueError(f"{task} supports robots='Panda' only, got {robots!r}")
        extra = {k: v for k, v in given.items() if k in extra_names}
        passthrough = {k: v for k, v in given.items() if k not in own and k not in extra_names}
        opts = cls(**{k: v for k, v in given.items() if k in own}, robosuite_kwargs=passthrough)
        opts._validate(default_object_xy, table_size)
        return opts, extra

    def _validate(self, default_object_xy: Any, table_size: Any) -> None:
        seed = self.robosuite_kwargs.get("seed")
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed must be a whole number >= 0 (or None), got {seed!r}")
        given_xy = self.object_xy
        self.object_xy = _xy_option("object_xy", default_object_xy if given_xy is None else given_xy)
        given_offset, given_range = self.object_offset, self.object_xy_range
        self.object_offset = _xy_option("object_offset", given_offset)
        self.object_xy_range = _xy_option("object_xy_range", given_range)
        if np.any(self.object_xy_range < 0):
            raise ValueError(f"object_xy_range must be non-negative (rx, ry), got {given_range!r}")
        reach = np.abs(self.object_xy + self.object_offset) + self.object_xy_range
        half_table = 0.5 * np.array(table_size[:2]) - TABLE_EDGE_MARGIN
        if np.any(reach > half_table):
            raise ValueError(
                f"object_xy + object_offset +- object_xy_range reaches (x, y) = +-{reach.round(3).tolist()} m, "
                f"off the table (|x|, |y| must stay within {half_table.round(3).tolist()} m)"
            )
        noise = self.joint_noise
        if isinstance(noise, bool) or not isinstance(noise, (int, float)) or not 0.0 <= noise < 0.5:
            raise ValueError(f"joint_noise must be a fraction of the joint range in [0, 0.5), got {noise!r}")
        self.joint_noise = float(noise)
        self.grasp_friction_range = _factor_range_option(
            "grasp_friction_range", self.grasp_friction_range, "on the model's friction", MIN_GRASP_FRICTION_SCALE
        )
        self.object_mass_range = _factor_range_option(
            "object_mass_range", self.object_mass_range, "on the objects' mass", MIN_OBJECT_MASS_SCALE, MAX_OBJECT_MASS_SCALE
        )
        self.reward = R.validate_weights(R.BASELINE_WEIGHTS if self.reward is None else self.reward)
        for name in ("distance_scale", "velocity_radius", "lift_switch_distance", "lift_height", "friction_smoothing"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
            setattr(self, name, float(value))
        if not 0.0 <= self.joint_limit_tolerance < 0.5:
            raise ValueError(f"joint_limit_tolerance must be in [0, 0.5), got {self.joint_limit_tolerance!r}")
        self.joint_limit_tolerance = float(self.joint_limit_tolerance)
        if self.contact_geoms not in ("pads", "fingers"):
            raise ValueError(f"contact_geoms must be 'pads' or 'fingers', got {self.contact_geoms!r}")
        for flag in ("observe_object_orientation", "terminate_on_success", "lean_step", "hard_reset"):
            value = getattr(self, flag)
            if not isinstance(value, (bool, np.bool_)):  # bool("false") is True: a string must not pass as a flag
                raise ValueError(f"{flag} must be true or false, got {value!r}")
            setattr(self, flag, bool(value))
        horizon = self.horizon
        if isinstance(horizon, (bool, np.bool_)) or not isinstance(horizon, (int, np.integer)) or horizon < 1:
            raise ValueError(f"horizon must be a whole number of policy steps >= 1, got {horizon!r}")
        self.horizon = int(horizon)
        freq = self.control_freq
        if isinstance(freq, (bool, np.bool_)) or not isinstance(freq, (int, float)) or not (math.isfinite(freq) and freq > 0):
            raise ValueError(f"control_freq must be a positive number of policy steps a second (Hz), got {freq!r}")
        dt = self.physics_timestep
        substeps = (1.0 / freq) / dt if dt > 0 else 0.0
        if not (isinstance(dt, (int, float)) and dt > 0 and abs(substeps - round(substeps)) < 1e-9 and round(substeps) >= 1):
            raise ValueError(
                f"physics_timestep must be a positive number of seconds that divides the policy interval 1/control_freq "
                f"= {1.0 / freq:g} s, got {dt!r}"
            )
        self.physics_timestep = float(dt)
        self.initial_qpos = np.array(self.initial_qpos, dtype=np.float64)
        if self.initial_qpos.shape != (7,):
            raise ValueError(f"initial_qpos must have 7 entries, got {len(self.initial_qpos)}")

    def controller_params(self) -> dict[str, Any]:
        return dict(kv=self.kv, max_joint_velocity=self.max_joint_velocity, friction_smoothing=self.friction_smoothing)


def _xy_option(name: str, value: Any) -> np.ndarray:
    """Parse an (x, y) option (tuple or YAML list) into a finite float array, naming the option on error."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (x, y) in metres, got {value!r}") from None
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be two finite numbers (x, y) in metres, got {value!r}")
    return arr


#: The smallest factor ``grasp_friction_range`` accepts: at a hundredth the cube already slips out of the
#: scripted grasp (tests/test_grasp_friction.py), so smaller factors would only train for a grasp nothing holds.
MIN_GRASP_FRICTION_SCALE = 0.01


#: The bounds of ``object_mass_range``: more than nothing, and at most ten times the model's, where the 6 cm
#: cube (0.216 kg) weighs 2.2 kg, near the Panda's 3 kg payload (Franka's datasheet) and past what its gripper
#: holds by friction.
MIN_OBJECT_MASS_SCALE = 1e-3
MAX_OBJECT_MASS_SCALE = 10.0


def _factor_range_option(
    name: str, value: Any, what: str, minimum: float, maximum: float = math.inf
) -> tuple[float, float] | None:
    """Parse a per-episode factor range (``grasp_friction_range``, ``object_mass_range``): None, or (lo, hi)
    with minimum <= lo <= hi <= maximum."""
    if value is None:
        return None
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = np.array([np.nan])
    if arr.shape != (2,) or not np.all(np.isfinite(arr)) or not minimum <= arr[0] <= arr[1] <= maximum:
        bound = f" <= {maximum:g}" if math.isfinite(maximum) else ""
        raise ValueError(f"{name} must be None or two factors (lo, hi) {what} with {minimum:g} <= lo <= hi{bound}, got {value!r}")
    return float(arr[0]), float(arr[1])
