"""The grasp-and-lift task shared by every object and scene: a robosuite ``ManipulationEnv``.

Subclasses only say what to grasp (``_make_object``) and, for scenes, what else is on the
table (``_make_scene_objects``). Everything else follows robosuite's hooks:
``_load_model`` builds the arena, robot and objects; ``_setup_references`` caches MuJoCo
ids; ``_setup_observables`` exposes the paper's 46-dim state as robosuite observables;
``_reset_internal`` places robot and object; ``reward`` and ``_check_success`` score a step.

The lean step path
------------------
robosuite's generic ``Robot.control`` machinery costs most of an env step (FACTS.md), so by
default (``lean_step=True``) ``step`` drives the same controller law directly on MuJoCo's
buffers: per physics substep ``ctrl <- law(state)``, ``mj_step2``, ``mj_step1``. Keeping
``mj_step1`` *after* the integration means positions, velocities, contacts, ``qM`` and
``qfrc_bias`` always describe the current state, so observations and rewards are never a
substep stale and the next controller call needs no extra ``mj_forward``. With
``lean_step=False`` the very same law runs through robosuite's registered composite
controller (``PAPER_JOINT_VELOCITY``), which tests use to check the two paths agree.
"""

from __future__ import annotations

import inspect
import math
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from typing import Any

import mujoco
import numpy as np
from robosuite.environments.base import REGISTERED_ENVS
from robosuite.environments.manipulation.manipulation_env import ManipulationEnv
from robosuite.models.arenas import TableArena
from robosuite.models.objects import MujocoObject
from robosuite.models.tasks import ManipulationTask
from robosuite.utils.observables import Observable, sensor

from rs_panda_grasp import rewards as R
from rs_panda_grasp.controllers.joint_velocity import (
    DEFAULT_FRICTION_SMOOTHING,
    DEFAULT_MAX_JOINT_VELOCITY,
    PAPER_KV,
    JointVelocityLaw,
    finger_targets,
    index_or_slice,
    paper_controller_config,
)

#: The authors' initial joint configuration (also robosuite's Panda default).
PAPER_Q0: tuple[float, ...] = (0.0, math.pi / 16, 0.0, -math.pi / 2 - math.pi / 3, 0.0, math.pi - 0.2, math.pi / 4)

#: Layout of the 46-dim state (paper Eq. 8, in the order of the authors' code).
#: Quaternions are robosuite's (x, y, z, w); velocities are world-frame, at the grip site.
STATE_LAYOUT: "OrderedDict[str, slice]" = OrderedDict(
    [
        ("joint_pos_sin", slice(0, 7)),
        ("joint_pos_cos", slice(7, 14)),
        ("joint_vel", slice(14, 21)),
        ("gripper_qpos", slice(21, 23)),
        ("eef_pos", slice(23, 26)),
        ("eef_quat", slice(26, 30)),
        ("eef_linvel", slice(30, 33)),
        ("eef_angvel", slice(33, 36)),
        ("object_pos", slice(36, 39)),
        ("object_quat", slice(39, 43)),
        ("gripper_to_object_pos", slice(43, 46)),
    ]
)
STATE_DIM = 46
#: Keys that make robosuite's GymWrapper produce exactly our vector. (Its default key order puts
#: ``object-state`` first: the same 46 numbers with the object block leading.)
GYM_WRAPPER_KEYS = ["robot0_proprio-state", "object-state"]
PROPRIO_KEYS = tuple(list(STATE_LAYOUT)[:8])
OBJECT_KEYS = tuple(list(STATE_LAYOUT)[8:])

#: An object this far (m) above its rest height counts as lifted off its support: a collision of
#: the *object* with an obstacle counts only then (the authors' code: success at about 1 cm up).
LIFTED_HEIGHT = 0.01
#: MuJoCo physics step (s): the paper's 500 Hz. ``deploy_check`` runs 1 ms, the Panda's 1 kHz.
PAPER_PHYSICS_TIMESTEP = 0.002
#: Objects must start at least this far (m) inside the table edge.
_TABLE_EDGE_MARGIN = 0.05
#: Joint noise never puts a joint closer than this (rad) to its limit.
_JOINT_NOISE_LIMIT_MARGIN = 1e-3

_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL)
_WARNING_INDEX = np.array([int(w) for w in _WARNINGS])

# Options of ManipulationEnv that users may still pass through (rendering, cameras, seed...).
_PASSTHROUGH = {
    name
    for name in inspect.signature(ManipulationEnv.__init__).parameters
    if name not in {"self", "robots", "controller_configs", "gripper_types", "base_types", "env_configuration"}
}


def _xy_option(name: str, value: Any) -> np.ndarray:
    """Parse an (x, y) option (tuple or YAML list) into a finite float array, naming the option on error."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (x, y) in metres, got {value!r}") from None
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be two finite numbers (x, y) in metres, got {value!r}")
    return arr


class PandaGraspEnv(ManipulationEnv):
    """A Panda grasps an object on a table and lifts it, driven by the paper's joint-velocity controller.

    Args (all keyword):
        robots: must be ``"Panda"`` (the gains and state are the Panda's).
        object_xy: nominal (x, y) of the object on the table, metres, world frame.
        object_offset: (dx, dy) metres added to the nominal position every episode: the paper's
            fixed displacements (+-8 cm in Table 2, +10 cm and +20 cm in Table 3).
        object_xy_range: (rx, ry) metres: each episode the object starts uniformly at random in
            [-rx, rx] x [-ry, ry] around the (offset) nominal position. Default (0, 0).
        joint_noise: initial-joint noise as a fraction of each joint's range (paper: 2%, Table 2):
            q_i = q0_i + u_i * joint_noise * (high_i - low_i), u_i ~ U(-1, 1) independently per
            joint, then clipped to stay 1e-3 rad inside the joint limits. Default 0.
        reward: term name -> weight (see :mod:`rs_panda_grasp.rewards`); default the paper's baseline.
        distance_scale: s in r_d = 1 - tanh(s d). Default 10 (the authors' code): with the paper's
            s = 1, r_d changes by only 0.025 between 2.5 cm and contact, so the last few centimetres
            of the approach (the part that decides a grasp) are barely rewarded; s = 10 gives 0.25.
        velocity_radius: r_v counts only within this distance of the object (paper: 8 cm).
        lift_switch_distance: grip-site distance that switches to the lift phase (paper: 2.5 cm).
        lift_height: success needs the object this far above its rest height (paper: 0.1 m).
        joint_limit_tolerance: a joint is "near a limit" when min(q - low, high - q) is below this
            fraction of its range high - low (paper: 15%; see ``rewards.joint_limit_proximity``).
        contact_geoms: which geoms make "a finger touches the object" (contact and success):
            ``"pads"`` (default), the two fingertip pads, i.e. the inner faces; or ``"fingers"``,
            any finger geom. With whole fingers a PPO probe learned to press the open fingers'
            outsides against the cube: "both fingers touching" on 402 of 600 steps with the
            gripper fully open and nothing lifted. Pads need the object between the fingers.
        scripted_start: probability that an episode starts where the scripted grasp
            (:mod:`rs_panda_grasp.scripted`) has brought the scene after k steps, k drawn uniformly
            from ``scripted_start_steps`` (default [0, 400]): a reverse curriculum for learning,
            so that grasping and lifting states are visited from the start of training. The
            episode then runs its full horizon from there. Default 0 (the paper's fixed start);
            evaluation always uses 0.
        terminate_on_success: end the episode at the first successful step. Default False: the
            paper runs fixed 600-step episodes and reports the number of steps with success.
        kv, max_joint_velocity, friction_smoothing: controller parameters (see the controller).
        physics_timestep: MuJoCo's step, seconds (default 0.002, the paper's 500 Hz); it must divide
            the policy interval. 0.001 runs the controller at the real Panda's 1 kHz (deploy_check).
        lean_step: use the lean step path (default) or robosuite's ``Robot.control`` path.
        initial_qpos: the robot's initial joints (default: the authors' q0).
        control_freq, horizon, hard_reset, seed, has_offscreen_renderer, ...: as in robosuite,
            with the paper's defaults (250 Hz policy, 600 steps) and ``hard_reset=False``.
    """

    #: Subclasses set a short description (README table) and may override the object position.
    description = ""
    default_object_xy: tuple[float, float] = (0.0, -0.1)
    robot_base_x: float = -0.5  # the authors' layout: robot base 0.5 m behind the table centre
    table_full_size = (0.8, 0.8, 0.05)
    table_offset = (0.0, 0.0, 0.8)
    use_object_obs = True  # robosuite's GymWrapper asks; the object block is always observed

    def __init__(
        self,
        robots: str | Sequence[str] = "Panda",
        *,
        object_xy: Sequence[float] | None = None,
        object_offset: Sequence[float] = (0.0, 0.0),
        object_xy_range: Sequence[float] = (0.0, 0.0),
        joint_noise: float = 0.0,
        reward: Mapping[str, float] | None = None,
        distance_scale: float = 10.0,
        velocity_radius: float = 0.08,
        lift_switch_distance: float = 0.025,
        lift_height: float = 0.1,
        joint_limit_tolerance: float = 0.15,
        contact_geoms: str = "pads",
        scripted_start: float = 0.0,
        scripted_start_steps: Sequence[int] = (0, 400),
        terminate_on_success: bool = False,
        kv: Sequence[float] = PAPER_KV,
        max_joint_velocity: float | Sequence[float] = DEFAULT_MAX_JOINT_VELOCITY,
        friction_smoothing: float = DEFAULT_FRICTION_SMOOTHING,
        lean_step: bool = True,
        physics_timestep: float = PAPER_PHYSICS_TIMESTEP,
        initial_qpos: Sequence[float] = PAPER_Q0,
        control_freq: float = 250,
        horizon: int = 600,
        hard_reset: bool = False,
        has_renderer: bool = False,
        has_offscreen_renderer: bool = False,
        use_camera_obs: bool = False,
        **robosuite_kwargs: Any,
    ) -> None:
        unknown = sorted(set(robosuite_kwargs) - _PASSTHROUGH - set(self._extra_option_names()))
        if unknown:
            valid = sorted(set(inspect.signature(PandaGraspEnv.__init__).parameters) - {"self", "robosuite_kwargs"})
            valid += sorted(_PASSTHROUGH - set(valid)) + sorted(self._extra_option_names())
            raise TypeError(
                f"{type(self).__name__}: unknown option(s) {', '.join(map(repr, unknown))}; valid options: {', '.join(valid)}"
            )
        extra = {k: robosuite_kwargs.pop(k) for k in list(robosuite_kwargs) if k in self._extra_option_names()}
        robot_list = [robots] if isinstance(robots, str) else list(robots)
        if robot_list != ["Panda"]:
            raise ValueError(f"{type(self).__name__} supports robots='Panda' only, got {robots!r}")
        self.object_xy = _xy_option("object_xy", self.default_object_xy if object_xy is None else object_xy)
        self.object_offset = _xy_option("object_offset", object_offset)
        self.object_xy_range = _xy_option("object_xy_range", object_xy_range)
        if np.any(self.object_xy_range < 0):
            raise ValueError(f"object_xy_range must be non-negative (rx, ry), got {object_xy_range!r}")
        reach = np.abs(self.object_xy + self.object_offset) + self.object_xy_range
        half_table = 0.5 * np.array(self.table_full_size[:2]) - _TABLE_EDGE_MARGIN
        if np.any(reach > half_table):
            raise ValueError(
                f"object_xy + object_offset +- object_xy_range reaches (x, y) = +-{reach.round(3).tolist()} m, "
                f"off the table (|x|, |y| must stay within {half_table.round(3).tolist()} m)"
            )
        if isinstance(joint_noise, bool) or not isinstance(joint_noise, (int, float)) or not 0.0 <= joint_noise < 0.5:
            raise ValueError(f"joint_noise must be a fraction of the joint range in [0, 0.5), got {joint_noise!r}")
        self.joint_noise = float(joint_noise)
        self.reward_weights = R.validate_weights(R.BASELINE_WEIGHTS if reward is None else reward)
        for name, value in (
            ("distance_scale", distance_scale),
            ("velocity_radius", velocity_radius),
            ("lift_switch_distance", lift_switch_distance),
            ("lift_height", lift_height),
        ):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        if not 0.0 <= joint_limit_tolerance < 0.5:
            raise ValueError(f"joint_limit_tolerance must be in [0, 0.5), got {joint_limit_tolerance!r}")
        self.distance_scale = float(distance_scale)
        self.velocity_radius = float(velocity_radius)
        self.lift_switch_distance = float(lift_switch_distance)
        self.lift_height = float(lift_height)
        self.joint_limit_tolerance = float(joint_limit_tolerance)
        if contact_geoms not in ("pads", "fingers"):
            raise ValueError(f"contact_geoms must be 'pads' or 'fingers', got {contact_geoms!r}")
        self.contact_geoms = contact_geoms
        if not (isinstance(scripted_start, (int, float)) and 0.0 <= scripted_start <= 1.0):
            raise ValueError(f"scripted_start must be a probability in [0, 1], got {scripted_start!r}")
        steps = tuple(scripted_start_steps)
        if len(steps) != 2 or not all(isinstance(k, int) and k >= 0 for k in steps) or steps[0] > steps[1]:
            raise ValueError(f"scripted_start_steps must be [min, max] non-negative integers, got {scripted_start_steps!r}")
        self.scripted_start = float(scripted_start)
        self.scripted_start_steps = steps
        self.scripted_start_taken = 0
        self.terminate_on_success = bool(terminate_on_success)
        self.lean_step = bool(lean_step)
        substeps = (1.0 / control_freq) / physics_timestep if physics_timestep > 0 else 0.0
        if not (isinstance(physics_timestep, (int, float)) and physics_timestep > 0 and abs(substeps - round(substeps)) < 1e-9 and round(substeps) >= 1):
            raise ValueError(
                f"physics_timestep must be a positive number of seconds that divides the policy interval 1/control_freq "
                f"= {1.0 / control_freq:g} s, got {physics_timestep!r}"
            )
        self.physics_timestep = float(physics_timestep)
        self.initial_qpos = np.array(initial_qpos, dtype=np.float64)
        if self.initial_qpos.shape != (7,):
            raise ValueError(f"initial_qpos must have 7 entries, got {len(self.initial_qpos)}")
        self._controller_params = dict(kv=kv, max_joint_velocity=max_joint_velocity, friction_smoothing=friction_smoothing)
        self._configure_extra(**extra)
        controller_config = paper_controller_config(**self._controller_params)
        self._law: JointVelocityLaw | None = None
        self._last_info: dict[str, Any] = {}
        super().__init__(
            robots=robot_list,
            controller_configs=controller_config,
            gripper_types="default",
            initialization_noise={"magnitude": 0.0, "type": "uniform"},
            control_freq=control_freq,
            horizon=horizon,
            hard_reset=hard_reset,
            has_renderer=has_renderer,
            has_offscreen_renderer=has_offscreen_renderer,
            use_camera_obs=use_camera_obs,
            **robosuite_kwargs,
        )

    def initialize_time(self, control_freq: float) -> None:
        """robosuite's timing, with our ``physics_timestep`` (default 2 ms, the paper's) in MuJoCo's model."""
        super().initialize_time(control_freq)
        self.model_timestep = self.physics_timestep
        if getattr(self, "sim", None) is not None:
            self.sim.model._model.opt.timestep = self.physics_timestep

    # ----------------------------------------------------------------- subclass hooks
    @classmethod
    def _extra_option_names(cls) -> tuple[str, ...]:
        """Constructor options that a subclass adds (handled by ``_configure_extra``)."""
        return ()

    def _configure_extra(self, **options: Any) -> None:
        """Store subclass options before the model is built."""

    def _make_object(self) -> MujocoObject:
        """The object to grasp (its name must be ``"object"``)."""
        raise NotImplementedError

    def _make_scene_objects(self) -> list[MujocoObject]:
        """Further fixed objects on the table (obstacles, conveyor...)."""
        return []

    def _object_reset_xy(self) -> np.ndarray:
        """Where the object starts this episode: nominal + offset + uniform noise from ``self.rng``."""
        xy = self.object_xy + self.object_offset
        if np.any(self.object_xy_range > 0):
            xy = xy + self.rng.uniform(-self.object_xy_range, self.object_xy_range)
        return xy

    def _object_support_z(self) -> float:
        """Height of the surface the object rests on at reset (the table top; the conveyor overrides)."""
        return self.table_top_z

    def _object_reset_quat(self) -> np.ndarray:
        """Initial orientation (w, x, y, z) of the object."""
        return np.array([1.0, 0.0, 0.0, 0.0])

    def _obstacle_geom_names(self) -> list[str]:
        """Geoms whose contact with the robot (or the lifted object) is a collision."""
        return []

    # ----------------------------------------------------------------- robosuite hooks
    def _load_model(self) -> None:
        super()._load_model()
        robot = self.robots[0]
        robot.robot_model.set_base_xpos([self.robot_base_x, 0.0, 0.0])
        robot.init_qpos = self.initial_qpos.copy()
        arena = TableArena(table_full_size=self.table_full_size, table_offset=self.table_offset)
        arena.set_origin([0, 0, 0])
        self.object = self._make_object()
        self.scene_objects = self._make_scene_objects()
        self.model = ManipulationTask(
            mujoco_arena=arena,
            mujoco_robots=[robot.robot_model],
            mujoco_objects=[self.object, *self.scene_objects],
        )
        self.table_top_z = float(arena.table_top_abs[2])

    def _setup_references(self) -> None:
        super()._setup_references()
        m = self.sim.model._model
        robot = self.robots[0]
        self._mj_model = m
        self._mj_data = self.sim.data._data
        self._arm_qpos = np.array(robot._ref_joint_pos_indexes, dtype=np.int64)
        self._arm_dof = np.array(robot._ref_joint_vel_indexes, dtype=np.int64)
        self._arm_act = np.array(robot._ref_actuators_indexes_dict["right"], dtype=np.int64)
        self._finger_qpos = np.array(robot._ref_gripper_joint_pos_indexes["right"], dtype=np.int64)
        self._finger_qvel = np.array(robot._ref_gripper_joint_vel_indexes["right"], dtype=np.int64)
        self._finger_act = np.array(robot._ref_joint_gripper_actuator_indexes["right"], dtype=np.int64)
        self._finger_ctrl_low = m.actuator_ctrlrange[self._finger_act, 0].copy()
        self._finger_ctrl_high = m.actuator_ctrlrange[self._finger_act, 1].copy()
        self._finger_closed = finger_targets(1.0, self._finger_ctrl_low, self._finger_ctrl_high)
        self._finger_span = finger_targets(-1.0, self._finger_ctrl_low, self._finger_ctrl_high) - self._finger_closed
        self._grip_site = int(robot.eef_site_id["right"])
        self._object_body = self.sim.model.body_name2id(self.object.root_body)
        self._object_qpos = self.sim.model.get_joint_qpos_addr(self.object.joints[0])[0]
        self._object_qvel = self.sim.model.get_joint_qvel_addr(self.object.joints[0])[0]
        self._joint_low = m.jnt_range[robot._ref_joint_indexes, 0].copy()
        self._joint_high = m.jnt_range[robot._ref_joint_indexes, 1].copy()
        geoms = robot.gripper["right"].important_geoms
        side = "fingerpad" if self.contact_geoms == "pads" else "finger"
        self._is_left = self._geom_mask(geoms[f"left_{side}"])
        self._is_right = self._geom_mask(geoms[f"right_{side}"])
        self._is_object = np.zeros(m.ngeom, dtype=bool)
        self._is_object[m.geom_bodyid == self._object_body] = True
        robot_root = self.sim.model.body_name2id(robot.robot_model.root_body)
        self._is_robot = m.body_rootid[m.geom_bodyid] == m.body_rootid[robot_root]
        self._is_obstacle = self._geom_mask(self._obstacle_geom_names())
        self._has_obstacles = bool(self._is_obstacle.any())
        self._contact_code = (self._is_left * 1 + self._is_right * 2 + self._is_object * 4).astype(np.int64)
        if np.any(self._contact_code > 4) or np.any(self._contact_code == 3):
            raise ValueError("a finger geom is also an object geom (or both fingers'): contact codes would be ambiguous")
        self._law = JointVelocityLaw(
            m,
            self._arm_dof,
            self._arm_act,
            n_substeps=self.n_substeps,
            **self._controller_params,
        )
        self._arm_qpos_sel = index_or_slice(self._arm_qpos)
        self._arm_dof_sel = index_or_slice(self._arm_dof)
        self._finger_qpos_sel = index_or_slice(self._finger_qpos)
        self._state = np.zeros(STATE_DIM)
        self._vel6 = np.zeros(6)
        self._quat_wxyz = np.zeros(4)

    def _geom_mask(self, names: Sequence[str]) -> np.ndarray:
        mask = np.zeros(self._mj_model.ngeom, dtype=bool)
        for name in names:
            mask[self.sim.model.geom_name2id(name)] = True
        return mask

    def _setup_observables(self) -> "OrderedDict[str, Observable]":
        """Only our 46-dim state (plus robosuite's camera observables, if enabled).

        Modalities ``robot0_proprio`` (36) and ``object`` (10) make robosuite's GymWrapper
        concatenate exactly the paper's vector.
        """
        observables: OrderedDict[str, Observable] = OrderedDict()
        for key in STATE_LAYOUT:
            modality = "robot0_proprio" if key in PROPRIO_KEYS else "object"
            name = f"robot0_{key}" if key in PROPRIO_KEYS else key
            observables[name] = Observable(
                name=name, sensor=self._state_sensor(key, modality), sampling_rate=self.control_freq
            )
        if self.use_camera_obs:
            for name, obs in super()._setup_observables().items():
                if obs.modality == "image":
                    observables[name] = obs
        return observables

    def _state_sensor(self, key: str, modality: str):
        part = STATE_LAYOUT[key]

        @sensor(modality=modality)
        def state_part(obs_cache):
            return self.state_vector()[part].copy()

        state_part.__name__ = key
        return state_part

    def _reset_internal(self) -> None:
        super()._reset_internal()
        d = self.sim.data
        if self.joint_noise > 0:
            span = self._joint_high - self._joint_low
            q = self.initial_qpos + self.rng.uniform(-1.0, 1.0, 7) * self.joint_noise * span
            d.qpos[self._arm_qpos] = np.clip(
                q, self._joint_low + _JOINT_NOISE_LIMIT_MARGIN, self._joint_high - _JOINT_NOISE_LIMIT_MARGIN
            )
        xy = self._object_reset_xy()
        self.object_start_xy = xy
        z = self._object_support_z() - float(self.object.bottom_offset[2])
        d.qpos[self._object_qpos : self._object_qpos + 3] = [xy[0], xy[1], z]
        d.qpos[self._object_qpos + 3 : self._object_qpos + 7] = self._object_reset_quat()
        d.qvel[self._object_qvel : self._object_qvel + 6] = 0.0
        d.qpos[self._finger_qpos] = [0.04, -0.04]  # fingers open, matching the open command at rest
        self._reset_scene()
        self.object_rest_z = z
        self._law.reset()
        d.ctrl[self._finger_act] = finger_targets(-1.0, self._finger_ctrl_low, self._finger_ctrl_high)
        self._warning_count = self._count_warnings()
        self._last_info = {}

    def reset(self):
        """robosuite's reset, then (with probability ``scripted_start``) a scripted warm start."""
        observations = super().reset()
        if self.scripted_start > 0.0 and self.rng.uniform() < self.scripted_start:
            from rs_panda_grasp.scripted import ScriptedGrasp

            k = int(self.rng.integers(self.scripted_start_steps[0], self.scripted_start_steps[1] + 1))
            script = ScriptedGrasp()
            script.reset(self)
            for _ in range(k):
                self._advance(script())
            self.scripted_start_taken = k
            self._law.reset_to(self._law.ref_goal)
            self._warning_count = self._count_warnings()
            observations = self._get_observations(force_update=True)
        else:
            self.scripted_start_taken = 0
        return observations

    def _reset_scene(self) -> None:
        """Place scene objects at reset (subclasses); ``self.object_start_xy`` is this episode's object spot."""

    # ----------------------------------------------------------------- state
    @property
    def n_substeps(self) -> int:
        return int(round(self.control_timestep / self.model_timestep))

    def state_vector(self) -> np.ndarray:
        """The paper's 46-dim state from the current MuJoCo data (see ``STATE_LAYOUT``)."""
        m, d, s = self._mj_model, self._mj_data, self._state
        q = d.qpos[self._arm_qpos_sel]
        np.sin(q, out=s[0:7])
        np.cos(q, out=s[7:14])
        s[14:21] = d.qvel[self._arm_dof_sel]
        s[21:23] = d.qpos[self._finger_qpos_sel]
        s[23:26] = d.site_xpos[self._grip_site]
        mujoco.mju_mat2Quat(self._quat_wxyz, d.site_xmat[self._grip_site])
        s[26:29] = self._quat_wxyz[1:]
        s[29] = self._quat_wxyz[0]
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, self._grip_site, self._vel6, 0)
        s[30:33] = self._vel6[3:]
        s[33:36] = self._vel6[:3]
        s[36:39] = d.xpos[self._object_body]
        xq = d.xquat[self._object_body]
        s[39:42] = xq[1:]
        s[42] = xq[0]
        s[43:46] = s[23:26] - s[36:39]
        return s

    def finger_contacts(self) -> tuple[bool, bool]:
        """(left, right): whether each finger touches the object, from MuJoCo's contact list.

        Each geom carries a code (left finger 1, right finger 2, object 4); a contact's two codes
        sum to 5 exactly for left-finger/object and to 6 for right-finger/object, so one
        ``bincount`` over the contact list answers both.
        """
        d = self._mj_data
        if d.ncon == 0:
            return False, False
        sums = self._contact_code[d.contact.geom].sum(axis=1)
        counts = np.bincount(sums, minlength=7)
        return bool(counts[5]), bool(counts[6])

    def obstacle_collision(self, object_lifted: bool) -> tuple[str, str] | None:
        """The first (geom, geom) pair where the robot, or the lifted object, touches an obstacle."""
        d = self._mj_data
        if d.ncon == 0 or not self._has_obstacles:
            return None
        g1 = d.contact.geom1
        g2 = d.contact.geom2
        hitter = self._is_robot | (self._is_object if object_lifted else False)
        hits = (self._is_obstacle[g1] & hitter[g2]) | (self._is_obstacle[g2] & hitter[g1])
        if not hits.any():
            return None
        i = int(np.flatnonzero(hits)[0])
        return (self.sim.model.geom_id2name(int(g1[i])), self.sim.model.geom_id2name(int(g2[i])))

    def _count_warnings(self) -> int:
        number = self._mj_data.warning.number  # one array read, not three struct lookups
        return int(number[_WARNING_INDEX].sum())

    # ----------------------------------------------------------------- stepping
    def _validate_action(self, action: Any) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (8,):
            raise ValueError(
                f"{type(self).__name__}: action must have shape (8,) (7 joint velocities + 1 gripper), got shape {a.shape}"
            )
        # a finite sum proves every entry finite (cheap); only a non-finite sum needs the full check
        if not math.isfinite(float(np.add.reduce(a))) and not np.all(np.isfinite(a)):
            bad = np.flatnonzero(~np.isfinite(a)).tolist()
            raise ValueError(f"{type(self).__name__}: action has non-finite entries at indices {bad}: {a.tolist()}")
        return a

    def _advance(self, action: np.ndarray) -> None:
        """One policy step of control and physics on the lean path."""
        d, law = self._mj_data, self._law
        law.set_goal(action[:7])
        grip = min(1.0, max(-1.0, float(action[7])))  # finger_targets, with its constants precomputed
        d.ctrl[self._finger_act] = self._finger_closed + (0.5 * (1.0 - grip)) * self._finger_span
        law.step_physics(self._mj_model, d)
        self._advance_scene()

    def _advance_scene(self) -> None:
        """Per-step scene bookkeeping (subclasses)."""

    def step(self, action):
        """robosuite's step: (observation dict, reward, done, info)."""
        a = self._validate_action(action)
        if not self.lean_step:
            return super().step(a)
        if self.done:
            raise ValueError("executing action in terminated episode")
        self.timestep += 1
        self._advance(a)
        self.cur_time += self.control_timestep
        reward, done, info = self._post_action(a)
        if self.viewer is not None and self.renderer != "mujoco":
            self.viewer.update()
        return self._get_observations(force_update=True), reward, done, info

    def step_vector(self, action) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Lean step for learning: (46-dim state, reward, terminated, truncated, info), no observables."""
        a = self._validate_action(action)
        if self.done:
            raise ValueError("executing action in terminated episode")
        self.timestep += 1
        if self.lean_step:
            self._advance(a)
        else:
            for i in range(self.n_substeps):
                self.sim.step1()
                self._pre_action(a, policy_step=(i == 0))
                self.sim.step2()
        self.cur_time += self.control_timestep
        reward, _, info = self._post_action(a)
        terminated = bool(info["success"] and self.terminate_on_success)
        truncated = bool(not terminated and self.done)
        obs = self._state.copy()  # _evaluate computed it from this very data
        if info["sim_unstable"]:
            np.nan_to_num(obs, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        return obs, reward, terminated, truncated, info

    def _post_action(self, action):
        if not self.lean_step:
            self.sim.step1()  # robosuite's lite path leaves kinematics one substep stale
        reward, info = self._evaluate(action)
        self.done = bool(
            (self.timestep >= self.horizon and not self.ignore_done)
            or (self.terminate_on_success and info["success"])
            or info["sim_unstable"]
        )
        return reward, self.done, info

    def reward(self, action=None) -> float:
        """Weighted reward of the current state (robosuite hook)."""
        return self._evaluate(np.zeros(8) if action is None else np.asarray(action, dtype=np.float64))[0]

    def _check_success(self) -> bool:
        """Both fingers touch the object and it is ``lift_height`` above its rest height."""
        left, right = self.finger_contacts()
        return bool(left and right and self.object_height() > self.lift_height)

    @property
    def reward_scale(self) -> float:
        """Largest per-step reward of the current weights (robosuite's GymWrapper reads it)."""
        lift = sum(w for k, w in self.reward_weights.items() if R.TERM_PHASE[k] == R.LIFT and w > 0)
        reach = sum(w for k, w in self.reward_weights.items() if R.TERM_PHASE[k] == R.REACH and w > 0)
        return float(max(lift, reach))

    def object_height(self) -> float:
        """Object height above its rest height, metres."""
        return float(self._mj_data.xpos[self._object_body][2] - self.object_rest_z)

    def _evaluate(self, action: np.ndarray) -> tuple[float, dict]:
        d = self._mj_data
        unstable = self._count_warnings() > self._warning_count or not bool(np.isfinite(d.qacc).all())
        s = self.state_vector()
        dx, dy, dz = s[43:46].tolist()
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        left, right = self.finger_contacts()
        height = self.object_height()
        success = bool(left and right and height > self.lift_height)
        phase = R.LIFT if distance < self.lift_switch_distance else R.REACH
        grip = float(action[7])
        q = d.qpos[self._arm_qpos_sel]
        near_limit = R.joint_limit_proximity(q, self._joint_low, self._joint_high, self.joint_limit_tolerance)
        qacc = d.qacc[self._arm_dof_sel]
        collision = self.obstacle_collision(object_lifted=height > LIFTED_HEIGHT)
        r_d = R.distance_reward(distance, self.distance_scale)
        r_v = R.velocity_reward(s[30:36], distance, self.velocity_radius)
        terms = {
            "reach_distance": r_d,
            "reach_velocity": r_v,
            "reach_gripper_open": R.gripper_open_reward(grip),
            "lift_distance": r_d,
            "lift_velocity": r_v,
            "lift_gripper_close": R.gripper_close_reward(grip),
            "lift_contact": R.contact_reward(left, right),
            "lift_success": R.success_reward(success),
            "lift_height": R.lift_height_reward(left and right, height, self.lift_height),
            "joint_limits": R.joint_limit_penalty(near_limit),
            "smoothness": R.smoothness_penalty(qacc),
            "collision": R.collision_penalty(collision is not None),
        }
        total, gated = R.combine(terms, self.reward_weights, phase)
        if unstable or not math.isfinite(total):
            total = 0.0
        info = {
            "terms": gated,
            "phase": phase,
            "success": success,
            "left_finger_contact": left,
            "right_finger_contact": right,
            "grasped": bool(left and right),
            "distance": distance,
            "object_height": height,
            "joints_near_limit": near_limit,  # a fresh array every step
            "mean_abs_qacc": float(np.add.reduce(np.abs(qacc))) / len(qacc),
            "collision": collision is not None,
            "collision_pair": collision,
            "sim_unstable": bool(unstable),
        }
        self._last_info = info
        return float(total), info


# The base is abstract: keep it out of robosuite's registry (its metaclass registers every subclass).
REGISTERED_ENVS.pop("PandaGraspEnv", None)
