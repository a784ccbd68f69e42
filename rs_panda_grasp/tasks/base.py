"""The grasp-and-lift task shared by every object and scene: a robosuite ``ManipulationEnv``.

Subclasses only say what to grasp (``_make_object``) and, for scenes, what else is on the
table (``_make_scene_objects``). Everything else follows robosuite's hooks:
``_load_model`` builds the arena, robot and objects; ``_setup_references`` caches MuJoCo
ids; ``_setup_observables`` exposes the paper's 46-dim state as robosuite observables
(:mod:`~rs_panda_grasp.tasks.observation`);
``_reset_internal`` places robot and object; ``reward`` and ``_check_success`` score a step.

The lean step path
------------------
robosuite's generic ``Robot.control`` machinery costs most of an env step (docs/facts.md), so by
default (``lean_step=True``) ``step`` drives the same controller law directly on MuJoCo's
buffers: per physics substep ``ctrl <- law(state)``, ``mj_step2``, ``mj_step1``. Keeping
``mj_step1`` *after* the integration means positions, velocities, contacts, ``qM`` and
``qfrc_bias`` always describe the current state, so observations and rewards are never a
substep stale and the next controller call needs no extra ``mj_forward``. With
``lean_step=False`` the very same law runs through robosuite's registered composite
controller (``PAPER_JOINT_VELOCITY``), which tests use to check the two paths agree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np
from robosuite.environments.base import REGISTERED_ENVS
from robosuite.environments.manipulation.manipulation_env import ManipulationEnv
from robosuite.models.arenas import TableArena
from robosuite.models.objects import MujocoObject
from robosuite.models.tasks import ManipulationTask

from rs_panda_grasp import rewards as R
from rs_panda_grasp.controllers.joint_velocity import (
    JointVelocityLaw,
    finger_targets,
    index_or_slice,
    paper_controller_config,
)
from rs_panda_grasp.tasks import compiled
from rs_panda_grasp.tasks.dynamics import GraspFriction, ObjectMass, grasp_geoms, object_bodies
from rs_panda_grasp.tasks.options import PAPER_PHYSICS_TIMESTEP, PAPER_Q0, TaskOptions
from rs_panda_grasp.tasks.observation import StateObservation
from rs_panda_grasp.tasks.scoring import LIFTED_HEIGHT, GraspScoring
from rs_panda_grasp.tasks.state import (
    ACTION_DIM,
    ARM_DOF,
    GRIPPER,
    GYM_WRAPPER_KEYS,
    OBJECT_KEYS,
    OPEN_FINGER_QPOS,
    PROPRIO_KEYS,
    STATE_DIM,
    STATE_LAYOUT,
)

__all__ = [
    "ACTION_DIM", "GYM_WRAPPER_KEYS", "LIFTED_HEIGHT", "OBJECT_KEYS", "PAPER_PHYSICS_TIMESTEP", "PAPER_Q0",
    "PROPRIO_KEYS", "STATE_DIM", "STATE_LAYOUT", "PandaGraspEnv",
]

#: Joint noise never puts a joint closer than this (rad) to its limit.
_JOINT_NOISE_LIMIT_MARGIN = 1e-3
_OPTION_ATTRIBUTES = (
    "object_xy", "object_offset", "object_xy_range", "joint_noise", "grasp_friction_range", "object_mass_range", "distance_scale", "velocity_radius", "lift_switch_distance",
    "lift_height", "joint_limit_tolerance", "contact_geoms", "observe_object_orientation", "terminate_on_success", "lean_step", "physics_timestep", "initial_qpos",
)


class PandaGraspEnv(GraspScoring, StateObservation, ManipulationEnv):
    """A Panda grasps an object on a table and lifts it, driven by the paper's joint-velocity controller.

    Its options (all keyword) are :class:`~rs_panda_grasp.tasks.options.TaskOptions`, where each is
    documented and checked, plus robosuite's own ``ManipulationEnv`` options and a subclass's extra ones.
    """

    #: Subclasses set a short description (README table) and may override the object position.
    description = ""
    default_object_xy: tuple[float, float] = (0.0, -0.1)
    robot_base_x: float = -0.5  # the authors' layout: robot base 0.5 m behind the table centre
    table_full_size = (0.8, 0.8, 0.05)
    table_offset = (0.0, 0.0, 0.8)
    use_object_obs = True  # robosuite's GymWrapper asks; the object block is always observed

    def __init__(self, robots: str | Sequence[str] = "Panda", **options: Any) -> None:
        opts, extra = TaskOptions.parse(
            type(self).__name__, robots, options, self._extra_option_names(), self.default_object_xy, self.table_full_size
        )
        self.options = opts
        for name in _OPTION_ATTRIBUTES:  # the validated options the hooks read, as attributes
            setattr(self, name, getattr(opts, name))
        self.reward_weights = opts.reward  # a read-only mapping; assign a new one to change weights
        self._controller_params = opts.controller_params()
        self._configure_extra(**extra)
        self._law: JointVelocityLaw | None = None
        self._grasp_friction: GraspFriction | None = None
        self._object_mass: ObjectMass | None = None
        self._last_info: dict[str, Any] = {}
        super().__init__(
            robots=["Panda"],
            controller_configs=paper_controller_config(**self._controller_params),
            gripper_types="default",
            initialization_noise={"magnitude": 0.0, "type": "uniform"},
            control_freq=opts.control_freq,
            horizon=opts.horizon,
            hard_reset=opts.hard_reset,
            has_renderer=opts.has_renderer,
            has_offscreen_renderer=opts.has_offscreen_renderer,
            use_camera_obs=opts.use_camera_obs,
            **opts.robosuite_kwargs,
        )

    @property
    def reward_weights(self) -> Mapping[str, float]:
        """The reward's weights by term name (read-only: assigning a new mapping rebuilds the per-step sum)."""
        return self._reward_weights

    @reward_weights.setter
    def reward_weights(self, weights: Mapping[str, float]) -> None:
        self._reward_weights = MappingProxyType(R.validate_weights(weights))
        self._weighted_sum = R.WeightedSum(self._reward_weights)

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
        self._joint_band = R.joint_limit_band(self._joint_low, self._joint_high, self.joint_limit_tolerance)
        self._setup_state_views()

    def _geom_mask(self, names: Sequence[str]) -> np.ndarray:
        mask = np.zeros(self._mj_model.ngeom, dtype=bool)
        for name in names:
            mask[self.sim.model.geom_name2id(name)] = True
        return mask

    def _reset_internal(self) -> None:
        super()._reset_internal()
        d = self.sim.data
        if self.joint_noise > 0:
            span = self._joint_high - self._joint_low
            q = self.initial_qpos + self.rng.uniform(-1.0, 1.0, ARM_DOF) * self.joint_noise * span
            d.qpos[self._arm_qpos] = np.clip(
                q, self._joint_low + _JOINT_NOISE_LIMIT_MARGIN, self._joint_high - _JOINT_NOISE_LIMIT_MARGIN
            )
        xy = self._object_reset_xy()
        self.object_start_xy = xy
        z = self._object_support_z() - float(self.object.bottom_offset[2])
        d.qpos[self._object_qpos : self._object_qpos + 3] = [xy[0], xy[1], z]
        d.qpos[self._object_qpos + 3 : self._object_qpos + 7] = self._object_reset_quat()
        d.qvel[self._object_qvel : self._object_qvel + 6] = 0.0
        d.qpos[self._finger_qpos] = OPEN_FINGER_QPOS  # fingers open, matching the open command at rest
        self._reset_scene()
        self.object_rest_z = z
        self._law.reset()
        d.ctrl[self._finger_act] = finger_targets(-1.0, self._finger_ctrl_low, self._finger_ctrl_high)
        self._warning_count = self._count_warnings()
        self._last_info = {}
        if self.grasp_friction_range is not None:  # last: every other draw of the start is as without it
            low, high = np.log(self.grasp_friction_range)
            self.grasp_friction.set_scale(math.exp(self.rng.uniform(low, high)))
        if self.object_mass_range is not None:  # after the friction: its draws are as without this one
            low, high = np.log(self.object_mass_range)
            self.object_mass.set_scale(math.exp(self.rng.uniform(low, high)))

    @property
    def grasp_friction(self) -> GraspFriction:
        """The grasp's friction in the live model (built again if a hard reset rebuilt the model)."""
        if self._grasp_friction is None or self._grasp_friction.model is not self._mj_model:
            self._grasp_friction = GraspFriction(self._mj_model, grasp_geoms(self))
        return self._grasp_friction

    @property
    def object_mass(self) -> ObjectMass:
        """The objects' mass in the live model (built again if a hard reset rebuilt the model)."""
        if self._object_mass is None or self._object_mass.model is not self._mj_model:
            self._object_mass = ObjectMass(self._mj_model, object_bodies(self))
        return self._object_mass

    def advance_unscored(self, action: np.ndarray) -> None:
        """One policy step of control and physics before the episode's first step: not counted, not scored.

        For a warm start (the gymnasium front end's ``scripted_start``); call :meth:`start_episode_here` after the last.
        """
        self._advance(action)

    def start_episode_here(self) -> None:
        """Make the current state the episode's start: the controller holds it, warnings count from here."""
        self._law.reset_to(self._law.ref_goal)
        self._warning_count = self._count_warnings()

    def reset(self):
        """robosuite's reset; after ``close()`` the simulation is built again (as a hard reset would), so a closed
        env can be reused as stock robosuite envs, which hard-reset by default, can."""
        if self.sim is None:
            self._load_model()
            self._initialize_sim()
        return super().reset()

    def _reset_scene(self) -> None:
        """Place scene objects at reset (subclasses); ``self.object_start_xy`` is this episode's object spot."""

    # ----------------------------------------------------------------- state
    @property
    def n_substeps(self) -> int:
        return int(round(self.control_timestep / self.model_timestep))

    # ----------------------------------------------------------------- stepping
    def _validate_action(self, action: Any) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (ACTION_DIM,):
            raise ValueError(
                f"{type(self).__name__}: action must have shape ({ACTION_DIM},) ({ARM_DOF} joint velocities + 1 gripper), "
                f"got shape {a.shape}"
            )
        # a finite sum proves every entry finite (cheap); only a non-finite sum needs the full check
        if not math.isfinite(float(np.add.reduce(a))) and not np.all(np.isfinite(a)):
            bad = np.flatnonzero(~np.isfinite(a)).tolist()
            raise ValueError(f"{type(self).__name__}: action has non-finite entries at indices {bad}: {a.tolist()}")
        return a

    def _advance(self, action: np.ndarray) -> None:
        """One policy step of control and physics on the lean path."""
        d, law = self._mj_data, self._law
        # finger_targets, with its constants precomputed
        compiled.set_finger_targets(self._ctrl_view, self._finger_act, self._finger_closed, self._finger_span, float(action[GRIPPER]))
        law.step_interval(self._mj_model, d, action[:ARM_DOF])  # set_goal + step_physics, compiled
        self._advance_scene()

    def _advance_scene(self) -> None:
        """Per-step scene bookkeeping (subclasses)."""

    def step(self, action):
        """robosuite's step: (observation dict, reward, done, info)."""
        a = self._validate_action(action)
        if not self.lean_step:
            _, reward, done, info = super().step(a)
            # robosuite samples observables inside its substep loop, before _post_action's step1
            # refreshes kinematics: sample the control-rate ones again, so that they are never a substep stale
            return self._observations_after_step(substeps_ran=True), reward, done, info
        if self.done:
            raise ValueError("executing action in terminated episode")
        self.timestep += 1
        self._advance(a)
        self.cur_time += self.control_timestep
        reward, done, info = self._post_action(a)
        if self.viewer is not None and self.renderer != "mujoco":
            self.viewer.update()
        self._state_is_current = True  # _evaluate computed it from this data: the observables need not again
        return self._observations_after_step(substeps_ran=False), reward, done, info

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


# The base is abstract: keep it out of robosuite's registry (its metaclass registers every subclass).
REGISTERED_ENVS.pop("PandaGraspEnv", None)
