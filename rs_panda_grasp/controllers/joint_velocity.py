"""The paper's joint-velocity controller (Eq. 9-10) and its robosuite plumbing.

    tau = M(q) k_v (qdot_ref - qdot) + C(q, qdot) + g(q) + tau_f

``C + g`` is MuJoCo's ``qfrc_bias``; ``M(q) v`` comes from ``mj_mulM`` (the joint
armature included); ``tau_f`` compensates the model's passive joint forces
(``-qfrc_passive``: viscous joint damping and robosuite's air drag, density 1.2, which on
the gripper's oversized inertia box reaches 0.2 N m at joint 7, more than joint 7's whole
``M k_v`` authority) and, as a feed-forward on the commanded direction, its dry friction
(``dof_frictionloss * tanh(qdot_ref / friction_smoothing)``). Feeding dry
friction forward on the *reference* rather than the measured velocity keeps the loop
stable: a term in ``tanh(qdot / eps)`` would act as a large negative damping around
zero velocity, far larger than joint 7's ``M k_v`` of about 0.07 N m s/rad.

The reference is linearly interpolated between policy steps: with ``n`` physics
substeps per policy step, substep ``k = 1..n`` uses ``ref_prev + k/n (ref_new - ref_prev)``,
so the new reference is reached at the end of the policy interval.

Two entry points share one implementation (:class:`JointVelocityLaw`):

* our task's lean step path calls the law directly on raw MuJoCo buffers;
* robosuite's generic ``Robot.control`` path goes through the registered composite
  controller ``PAPER_JOINT_VELOCITY`` (config: ``paper_joint_velocity.json``).
"""

from __future__ import annotations

import copy
import pathlib
from collections.abc import Callable, Sequence

import mujoco
import numpy as np
from robosuite.controllers import controller_factory
from robosuite.controllers.composite.composite_controller import (
    CompositeController,
    register_composite_controller,
)
from robosuite.controllers.parts.controller import Controller

from rs_panda_grasp.controllers import compiled

#: The paper's proportional velocity gains, joints 1..7 (Section 4.1.1).
PAPER_KV: tuple[float, ...] = (8.0, 7.0, 6.0, 4.0, 2.0, 0.5, 0.1)
#: Reference joint velocity, rad/s, commanded by an action of +-1. The paper's actions
#: are reference velocities in [-1, 1] (rad/s); Franka's own limits are 2.175 rad/s
#: (joints 1-4) and 2.61 rad/s (joints 5-7), so the default stays inside them.
DEFAULT_MAX_JOINT_VELOCITY: tuple[float, ...] = (1.0,) * 7
#: Velocity scale (rad/s) of the smooth sign used for dry-friction feed-forward.
DEFAULT_FRICTION_SMOOTHING: float = 0.01

CONFIG_PATH = pathlib.Path(__file__).with_name("paper_joint_velocity.json")


def _as_vector(values: float | Sequence[float], n: int, name: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or {n} numbers, got {values!r}") from None
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or have {n} entries, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def index_or_slice(indices: Sequence[int]) -> slice | np.ndarray:
    """A slice for consecutive indices (a view: no copy, no fancy indexing), else the index array.

    Reading ``data.qvel[slice]`` costs a fraction of ``data.qvel[index_array]``, and a slice can be
    written through (``out=``), which matters at two controller calls per env step.
    """
    idx = np.asarray(indices, dtype=np.int64)
    if len(idx) and np.array_equal(idx, np.arange(idx[0], idx[0] + len(idx))):
        return slice(int(idx[0]), int(idx[0]) + len(idx))
    return idx


def finger_targets(grip_action: float, ctrl_low: np.ndarray, ctrl_high: np.ndarray) -> np.ndarray:
    """Map a gripper command in [-1, 1] (-1 fully open, +1 fully closed) to finger position targets.

    For each finger actuator the closed end of its control range is the one nearer zero.
    """
    a = min(1.0, max(-1.0, float(grip_action)))
    closed = np.where(np.abs(ctrl_low) < np.abs(ctrl_high), ctrl_low, ctrl_high)
    opened = np.where(np.abs(ctrl_low) < np.abs(ctrl_high), ctrl_high, ctrl_low)
    return closed + 0.5 * (1.0 - a) * (opened - closed)


class JointVelocityLaw:
    """Computes the paper's arm torques on raw MuJoCo structures, with no per-step allocation."""

    def __init__(
        self,
        model: mujoco.MjModel,
        dof_indices: Sequence[int],
        actuator_indices: Sequence[int],
        n_substeps: int,
        kv: Sequence[float] = PAPER_KV,
        max_joint_velocity: float | Sequence[float] = DEFAULT_MAX_JOINT_VELOCITY,
        friction_smoothing: float = DEFAULT_FRICTION_SMOOTHING,
    ) -> None:
        self.model = model
        self.dof = np.asarray(dof_indices, dtype=np.int64)
        self.actuators = np.asarray(actuator_indices, dtype=np.int64)
        n = len(self.dof)
        if len(self.actuators) != n:
            raise ValueError(f"{n} joints but {len(self.actuators)} actuators")
        if n_substeps < 1:
            raise ValueError(f"n_substeps must be >= 1, got {n_substeps}")
        self.n = n
        self.n_substeps = int(n_substeps)
        self.kv = _as_vector(kv, n, "kv")
        self.max_joint_velocity = _as_vector(max_joint_velocity, n, "max_joint_velocity")
        if np.any(self.max_joint_velocity <= 0):
            raise ValueError(f"max_joint_velocity must be positive, got {self.max_joint_velocity.tolist()}")
        if isinstance(friction_smoothing, bool) or not isinstance(friction_smoothing, (int, float)) or not friction_smoothing > 0:
            raise ValueError(f"friction_smoothing must be a positive number, got {friction_smoothing!r}")
        self.friction_smoothing = float(friction_smoothing)
        self.damping = model.dof_damping[self.dof].copy()
        self.frictionloss = model.dof_frictionloss[self.dof].copy()
        self.torque_low = model.actuator_ctrlrange[self.actuators, 0].copy()
        self.torque_high = model.actuator_ctrlrange[self.actuators, 1].copy()
        self._vec = np.zeros(model.nv)
        self._mv = np.zeros(model.nv)
        self.ref_prev = np.zeros(n)
        self.ref_goal = np.zeros(n)
        self.reference = np.zeros(n)
        self.substep = self.n_substeps
        self.torques = np.zeros(n)
        self._sel = index_or_slice(self.dof)
        self._act_sel = index_or_slice(self.actuators)
        self._diff = np.zeros(n)
        self._step = np.zeros(n)  # ref_goal - ref_prev of the current interval
        self._err = np.zeros(n)
        self._bound: mujoco.MjData | None = None  # the data whose buffers the views below read
        self._ff_one = np.zeros(n)
        #: One policy interval's references and their friction feed-forward, a row per substep.
        self._fractions = np.arange(1, self.n_substeps + 1) / self.n_substeps
        self._refs = np.zeros((self.n_substeps, n))
        self._ff = np.zeros((self.n_substeps, n))
        # the sparse inertia's layout and the index arrays, as the compiled kernels read them
        self._madr = model.dof_Madr.astype(np.int64)
        self._parent = model.dof_parentid.astype(np.int64)
        self._simple = model.dof_simplenum.astype(np.int64)
        #: Optional ``f(reference) -> reference`` applied at every physics tick (deploy_check's
        #: recorder and rate limiter); the interpolation then continues from what it returned.
        self.reference_hook: Callable[[np.ndarray], np.ndarray] | None = None

    def reset(self) -> None:
        """Zero reference: the arm holds still (gravity compensated)."""
        self.ref_prev[:] = 0.0
        self.ref_goal[:] = 0.0
        self.reference[:] = 0.0
        self._step[:] = 0.0
        self.substep = self.n_substeps

    def reset_to(self, reference: np.ndarray) -> None:
        """Hold ``reference`` (rad/s) as the settled reference, e.g. after a warm start."""
        self.ref_prev[:] = reference
        self.ref_goal[:] = reference
        self.reference[:] = reference
        self._step[:] = 0.0
        self.substep = self.n_substeps

    def set_goal(self, arm_action: np.ndarray) -> None:
        """Start a new policy interval towards ``clip(arm_action, -1, 1) * max_joint_velocity``."""
        self.ref_prev[:] = self.reference
        goal = self.ref_goal
        np.minimum(arm_action, 1.0, out=goal)  # np.clip's Python wrapper costs more than the clip
        np.maximum(goal, -1.0, out=goal)
        goal *= self.max_joint_velocity
        np.subtract(goal, self.ref_prev, out=self._step)
        self.substep = 0

    def next_reference(self) -> np.ndarray:
        """Advance one physics substep along the linear interpolation and return the reference."""
        if self.substep < self.n_substeps:
            self.substep += 1
        # (goal - prev) of the interval, computed once in set_goal; a hook changes the reference
        # only, so the next interval starts from what it returned
        np.multiply(self._step, self.substep / self.n_substeps, out=self._diff)
        np.add(self.ref_prev, self._diff, out=self.reference)
        if self.reference_hook is not None:
            self.reference[:] = self.reference_hook(self.reference)
        return self.reference

    def _bind(self, data: mujoco.MjData) -> None:
        """Views of ``data``'s joint rows (they follow MuJoCo's writes), taken once per MjData."""
        sel = self._sel
        self._qvel, self._bias, self._passive = data.qvel[sel], data.qfrc_bias[sel], data.qfrc_passive[sel]
        self._vec_rows = self._vec[sel] if isinstance(sel, slice) else None
        self._mv_rows = self._mv[sel] if isinstance(sel, slice) else None
        self._bound = data
        self._buffers = (data.qM, data.qvel, data.qfrc_bias, data.qfrc_passive, data.ctrl)

    def compute(self, data: mujoco.MjData, qdot_ref: np.ndarray) -> np.ndarray:
        """Torques for the current state; needs ``qM``, ``qfrc_bias`` and ``qfrc_passive`` current (mj_step1)."""
        ff = self._ff_one
        np.divide(qdot_ref, self.friction_smoothing, out=ff)
        np.tanh(ff, out=ff)
        ff *= self.frictionloss
        return self._torques(data, qdot_ref, ff)

    def _torques(self, data: mujoco.MjData, qdot_ref: np.ndarray, friction_ff: np.ndarray) -> np.ndarray:
        """``compute`` with the dry-friction feed-forward of ``qdot_ref`` already evaluated."""
        if data is not self._bound:
            self._bind(data)
        sel, err, tau = self._sel, self._err, self.torques
        if self._vec_rows is None:  # joints not consecutive: index arrays copy, so read afresh
            np.subtract(qdot_ref, data.qvel[sel], out=err)
            self._vec[sel] = self.kv * err
            mujoco.mj_mulM(self.model, data, self._mv, self._vec)
            np.add(self._mv[sel], data.qfrc_bias[sel], out=tau)
            np.subtract(tau, data.qfrc_passive[sel], out=tau)
        else:
            np.subtract(qdot_ref, self._qvel, out=err)
            np.multiply(self.kv, err, out=self._vec_rows)
            mujoco.mj_mulM(self.model, data, self._mv, self._vec)
            np.add(self._mv_rows, self._bias, out=tau)
            np.subtract(tau, self._passive, out=tau)
        tau += friction_ff
        np.maximum(tau, self.torque_low, out=tau)  # np.clip's Python wrapper costs more than the clip
        np.minimum(tau, self.torque_high, out=tau)
        return tau

    def step_physics(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """The policy interval's physics: per substep ``ctrl <- law(state)``, ``mj_step2``, ``mj_step1``.

        ``mj_step1`` after the integration leaves kinematics, contacts, ``qM`` and ``qfrc_bias``
        current, so the next substep's torques need no extra ``mj_forward`` and observations are
        never a substep stale. This is the law's plain numpy form; ``step_interval`` is the same
        arithmetic compiled, which the lean step path runs.
        """
        ctrl, act = data.ctrl, self._act_sel
        for _ in range(self.n_substeps):
            ctrl[act] = self.compute(data, self.next_reference())
            mujoco.mj_step2(model, data)
            mujoco.mj_step1(model, data)

    def step_interval(self, model: mujoco.MjModel, data: mujoco.MjData, arm_action: np.ndarray) -> None:
        """``set_goal(arm_action)`` then ``step_physics``, with the arithmetic compiled (:mod:`.compiled`).

        The same operations in the same order as the numpy path, so the same bits; the lean step
        calls this. A reference hook (deploy_check) needs the numpy path, which this then takes.
        """
        if self.reference_hook is not None:
            self.set_goal(arm_action)
            self.step_physics(model, data)
            return
        if data is not self._bound:
            self._bind(data)
        refs, ff = self._refs, self._ff
        compiled.interval_goal(arm_action, self.max_joint_velocity, self.reference, self.ref_prev, self.ref_goal,
                               self._step, self._fractions, self.friction_smoothing, refs, ff)
        np.tanh(ff, out=ff)  # numpy's tanh, as the numpy path: libm's may differ in the last bit
        qM, qvel, bias, passive, ctrl = self._buffers
        for k in range(self.n_substeps):
            compiled.arm_torques(qM, self._madr, self._parent, self._simple, self.dof, self.actuators, self.kv, refs[k], ff[k],
                                 self.frictionloss, qvel, bias, passive, self.torque_low, self.torque_high, self._vec, self._mv,
                                 ctrl, self.torques)
            mujoco.mj_step2(model, data)
            mujoco.mj_step1(model, data)
        self.reference[:] = refs[-1]
        self.substep = self.n_substeps


class PaperJointVelocityController(Controller):
    """robosuite part controller for the arm: the same law, reached through ``Robot.control``."""

    def __init__(
        self,
        sim,
        joint_indexes,
        actuator_range,
        kv: Sequence[float] = PAPER_KV,
        max_joint_velocity: float | Sequence[float] = DEFAULT_MAX_JOINT_VELOCITY,
        friction_smoothing: float = DEFAULT_FRICTION_SMOOTHING,
        policy_freq: float = 250,
        ref_name=None,
        part_name=None,
        naming_prefix=None,
        lite_physics: bool = True,
        actuator_indices: Sequence[int] | None = None,
        **_unused,
    ) -> None:
        super().__init__(
            sim,
            joint_indexes,
            actuator_range,
            ref_name=ref_name,
            part_name=part_name,
            naming_prefix=naming_prefix,
            lite_physics=lite_physics,
        )
        self.control_dim = len(self.qvel_index)
        self.input_min = -np.ones(self.control_dim)
        self.input_max = np.ones(self.control_dim)
        n_substeps = max(1, int(round((1.0 / policy_freq) / float(self.sim.model._model.opt.timestep))))  # not robosuite's 2 ms macro
        model = self.sim.model._model
        if actuator_indices is None:
            actuator_indices = [int(np.flatnonzero(model.actuator_trnid[:, 0] == j)[0]) for j in self.joint_index]
        self.law = JointVelocityLaw(
            model, self.qvel_index, actuator_indices, n_substeps, kv, max_joint_velocity, friction_smoothing
        )

    def set_goal(self, action) -> None:
        self.update()
        self.law.set_goal(np.asarray(action, dtype=np.float64))

    def run_controller(self) -> np.ndarray:
        self.update()
        self.torques = self.law.compute(self.sim.data._data, self.law.next_reference()).copy()
        super().run_controller()
        return self.torques

    def reset_goal(self) -> None:
        self.law.reset()

    @property
    def name(self) -> str:
        return "PAPER_JOINT_VELOCITY"


class FingerPositionController(Controller):
    """Gripper part controller: an absolute finger position command in [-1, 1] (negative opens)."""

    def __init__(self, sim, joint_indexes, actuator_range, part_name=None, naming_prefix=None, **_unused) -> None:
        super().__init__(
            sim, joint_indexes, actuator_range, ref_name=None, part_name=part_name, naming_prefix=naming_prefix
        )
        self.control_dim = 1
        self.input_min = -np.ones(1)
        self.input_max = np.ones(1)
        self.goal = finger_targets(-1.0, np.asarray(self.actuator_min), np.asarray(self.actuator_max))

    def set_goal(self, action) -> None:
        self.goal = finger_targets(float(np.asarray(action).reshape(-1)[0]), self.actuator_min, self.actuator_max)

    def run_controller(self) -> np.ndarray:
        super().run_controller()
        return self.goal

    def reset_goal(self) -> None:
        self.goal = finger_targets(-1.0, np.asarray(self.actuator_min), np.asarray(self.actuator_max))

    @property
    def name(self) -> str:
        return "PAPER_FINGER_POSITION"


_PART_CONTROLLERS = {"PAPER_JOINT_VELOCITY": PaperJointVelocityController, "PAPER_FINGER_POSITION": FingerPositionController}


@register_composite_controller
class PaperJointVelocityComposite(CompositeController):
    """Composite controller registered as ``PAPER_JOINT_VELOCITY``: our arm and finger parts."""

    name = "PAPER_JOINT_VELOCITY"

    def _init_controllers(self) -> None:
        for part_name, params in self.part_controller_config.items():
            cls = _PART_CONTROLLERS.get(params["type"])
            if cls is None:
                self.part_controllers[part_name] = controller_factory(
                    part_name=part_name, controller_type=params["type"], controller_params=params
                )
            else:
                self.part_controllers[part_name] = cls(**params)

    def set_goal(self, all_action) -> None:
        # Unlike the BASIC composite, the gripper command is not passed through
        # PandaGripper.format_action (an incremental open/close): ours is absolute.
        for part_name, controller in self.part_controllers.items():
            start, end = self._action_split_indexes[part_name]
            controller.set_goal(all_action[start:end])


def paper_controller_config(
    kv: Sequence[float] = PAPER_KV,
    max_joint_velocity: float | Sequence[float] = DEFAULT_MAX_JOINT_VELOCITY,
    friction_smoothing: float = DEFAULT_FRICTION_SMOOTHING,
) -> dict:
    """The composite config, loaded through robosuite's own loader, with our gains filled in."""
    from robosuite.controllers import load_composite_controller_config

    config = copy.deepcopy(load_composite_controller_config(controller=str(CONFIG_PATH)))
    arm = config["body_parts"]["right"]
    arm["kv"] = [float(k) for k in _as_vector(kv, 7, "kv")]
    arm["max_joint_velocity"] = [float(v) for v in _as_vector(max_joint_velocity, 7, "max_joint_velocity")]
    arm["friction_smoothing"] = float(friction_smoothing)
    return config
