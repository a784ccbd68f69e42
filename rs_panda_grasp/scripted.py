"""A scripted grasp: a Jacobian-based Cartesian controller that sends actions through ``env.step``.

It proves a task solvable with the paper's controller and action space, and gives a
reference behaviour for tests, videos and the obstacle scene (it comes straight down on
the object). Waypoints for the grip site: above the object, down to it, close, lift.
Joint velocities come from damped least squares on the grip-site Jacobian, holding the
initial hand orientation; they are then scaled into the [-1, 1] action. Until the fingers
close, the object's own horizontal velocity is fed forward, so the same script meets an
object carried by the conveyor instead of trailing behind it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from rs_panda_grasp.tasks.base import PandaGraspEnv

#: Arm joint indices of the Panda's upper-arm roll (joint 3) and forearm roll (joint 5).
UPPER_ARM_ROLL, FOREARM_ROLL = 2, 4
#: Arm joint index of the Panda's shoulder pitch (joint 2), the joint that raises the hand most per radian.
SHOULDER = 1
#: Options that may be negative: ``grasp_depth`` < 0 grasps above the object's origin.
SIGNED_OPTIONS = frozenset({"grasp_depth"})
#: Options that must be > 0: the task gain and top speed scale every command, and the roll weights divide
#: (the weighted least squares minimises qdot_i^2 / w_i).
POSITIVE_OPTIONS = frozenset({"gain", "max_speed", "upper_arm_roll_weight", "forearm_roll_weight"})


@dataclass
class ScriptedGrasp:
    """Stateful scripted policy; call :meth:`reset` at every episode start."""

    approach_height: float = 0.10
    #: Grip-site target below the object's origin (negative: above). The palm's collision mesh
    #: reaches to 2.2 cm above the grip site, so grasping a 6 cm cube at its centre presses the
    #: palm onto its top (and a conveyor cube off its course); 1 cm higher clears it.
    grasp_depth: float = -0.01
    lift_to: float = 0.18
    close_steps: int = 40
    gain: float = 10.0
    max_speed: float = 0.5
    orientation_gain: float = 2.0
    damping: float = 1e-3
    do_lift: bool = True
    track_object: bool = True
    #: Hand orientation to hold (3x3 world rotation); None: the episode's initial one. Behaviour
    #: cloning passes the orientation at q0 so that its labels are one function of the state.
    hold_rotation: np.ndarray | None = None
    #: Choose the stage from the current state alone (see :meth:`stage_from_state`) instead of the
    #: episode's history. A teacher that labels states another policy visits (DAgger) must be a
    #: function of the state: the history-driven script, shadowing a policy that hesitated, counts
    #: its 40 closing steps and then labels "lift" where nothing is held.
    stateless: bool = False
    #: Stateless stages: "close" within this distance (m) of the grasp point, "descend" within
    #: this horizontal distance above it, "failed" when the fingers are this close with nothing held.
    close_radius: float = 0.02
    descend_radius: float = 0.02
    closed_gap: float = 0.006
    settled_finger_speed: float = 0.01
    #: Gain of the secondary task that pushes joints out of the limit band (0: off). It acts in the
    #: null space of the grip-site task (the Panda's 7th degree of freedom, the elbow's swivel), so
    #: the hand's path is unchanged; a joint whose band the null space cannot leave (the elbow, joint
    #: 4, whose angle the shoulder-wrist distance fixes) is left to the task.
    limit_avoidance: float = 0.0
    #: Gain of the same push applied directly, outside the null space: the task loop then corrects
    #: the hand, so a joint the null space cannot move (the elbow at q0, on the edge of its band)
    #: still leaves the band, at the cost of a small detour of the hand.
    limit_push: float = 0.0
    #: Where the avoidance starts, as a fraction of each joint's range from its nearer limit (beyond
    #: the evaluation's 15% band, so that joints are pushed before they enter it).
    limit_margin: float = 0.22
    #: With the push on: joints inside the margin move at the push velocity alone and the hand's
    #: task is solved on the others (saturation in the null space, Flacco et al. 2012), instead of
    #: adding the push on top of the task, which the task loop then partly undoes.
    limit_clamp: bool = False
    #: Slope of the descent cone: how far off the object's axis (m per m of height) the hand may be
    #: and still start down. Wide is fast; narrow keeps the fingertips off the object's top edge.
    descend_cone: float = 0.3
    #: Descent funnel: while descending, the hand goes no lower than this many m above the grasp point
    #: per m of horizontal error beyond ``funnel_tolerance`` (0: off, straight down); it holds its height
    #: rather than rising, which would make a lagging hand oscillate. The hand lags the object's xy
    #: under the paper's velocity gains; coming down 1 cm off the 6 cm cube's axis puts a fingertip on
    #: its top edge and the grasp 2 cm too high, which slips at the lift.
    descend_funnel: float = 0.0
    funnel_tolerance: float = 0.004
    #: The funnel's floor is at most this many m above the grasp point (0: ``approach_height``). At the
    #: approach height's cap a hand still 2 cm off the 6 cm cube's axis comes down onto its top edge.
    funnel_ceiling: float = 0.0
    #: The funnel applies to objects at least this tall: the 6 cm cube's top edge catches a lagging
    #: finger (1 cm of clearance a side); on the 3 cm cylinder and the lying screwdriver the funnel made
    #: the fingers start closing above the object (cylinder on R: 197 -> 180 of 200 lifts).
    funnel_min_object_height: float = 0.05
    #: Smoother motion (docs/measurements.md, "What limits smoothing"). Braking: the hand's speed
    #: towards a target is capped at sqrt(2 a d) at distance d, so it arrives at a constant deceleration
    #: of this many m/s^2 instead of the P law's exponential approach (0: off).
    brake_deceleration: float = 0.0
    #: Far from its target the hand may go this many m/s per m of distance, above ``max_speed`` (0: off).
    #: The slow smoothing teacher reached far 6 cm cubes after step 330 of 600 and ran out of episode.
    far_speed_gain: float = 0.0
    #: Joint acceleration bound, rad/s^2 (0: off): each joint's reference stays within bound / k_v of
    #: its measured velocity, so the velocity law's acceleration k_v (ref - qdot) is at most the bound
    #: on every joint alike (a bound on ref - qdot alone would starve the wrist, k_v 0.5 and 0.1).
    joint_acceleration_limit: float = 0.0
    #: The hand's top speed (m/s) while lifting (0: ``max_speed``). Success is the object 0.1 m up at
    #: any step, and the lift reverses the shoulder's descent: a slower lift is a smaller reversal.
    lift_speed: float = 0.0
    #: Weights of the two roll joints in the damped least squares (1: plain DLS): the upper-arm roll
    #: (joint 3) and the forearm roll (joint 5). The solution minimises sum(qdot_i^2 / w_i) along the
    #: arm's one redundant direction; the plain minimum norm swings these joints back and forth as
    #: the arm turns, and weighting them down cut the teacher's L1 acceleration (docs/measurements.md).
    upper_arm_roll_weight: float = 1.0
    forearm_roll_weight: float = 1.0
    #: Lift with the shoulder alone (joint 2 at the lift's vertical speed over its own lever; the
    #: other joints hold, apart from the limit push) instead of the whole arm holding the hand's
    #: pose. The lift reverses the descent, and every joint that reverses pays its speed in L1
    #: acceleration; one joint pays once. The hand pitches by the lift's angle (~0.2 rad), which
    #: neither the grasp nor the success test minds (docs/measurements.md).
    shoulder_lift: bool = False

    def __post_init__(self) -> None:
        problem = self.option_problem()
        if problem is not None:
            raise ValueError(f"ScriptedGrasp: {problem}")

    def option_problem(self) -> str | None:
        """What is out of range among the numeric options, or None: a teacher config is checked before it runs."""
        for name, value in vars(self).items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or name in SIGNED_OPTIONS:
                continue
            if not math.isfinite(value):
                return f"{name} must be a finite number, got {value!r}"
            if name in POSITIVE_OPTIONS and value <= 0.0:
                return f"{name} must be > 0, got {value!r}"
            if value < 0.0:
                return f"{name} must be >= 0 (0 turns it off where it is optional), got {value!r}"
        if self.limit_margin >= 0.5:
            return f"limit_margin is a fraction of each joint's range from its nearer limit, < 0.5; got {self.limit_margin!r}"
        return None

    def reset(self, env: PandaGraspEnv) -> None:
        self.env = env
        self.stage = "approach"
        self.counter = 0
        d = env._mj_data
        initial = d.site_xmat[env._grip_site].reshape(3, 3)
        self.hold_rot = (initial if self.hold_rotation is None else np.asarray(self.hold_rotation).reshape(3, 3)).copy()
        # rows of the held rotation in the two orders of the cross product's terms (see _orientation_error)
        self._hold_rows_201 = self.hold_rot[[2, 0, 1]]
        self._hold_rows_120 = self.hold_rot[[1, 2, 0]]
        self._damping_eye = self.damping * np.eye(6)
        self.target_xy = env._mj_data.xpos[env._object_body][:2].copy()
        self._jacp = np.zeros((3, env._mj_model.nv))
        self._jacr = np.zeros((3, env._mj_model.nv))
        self._dls_weight = None
        if (self.upper_arm_roll_weight, self.forearm_roll_weight) != (1.0, 1.0):
            self._dls_weight = np.ones(len(env._arm_dof))
            self._dls_weight[[UPPER_ARM_ROLL, FOREARM_ROLL]] = self.upper_arm_roll_weight, self.forearm_roll_weight

    def speed_cap(self, distance: float) -> float:
        """The hand's top speed (m/s) at ``distance`` (m) from its target: max_speed, braking near it."""
        top = max(self.max_speed, self.far_speed_gain * distance)
        if self.brake_deceleration > 0.0:
            return min(top, math.sqrt(2.0 * self.brake_deceleration * distance))
        return top

    def _object_height_m(self) -> float:
        """The object's height at rest: twice its centre's height above what it stands on."""
        return 2.0 * (self.env.object_rest_z - self.env._object_support_z())

    def _orientation_error(self, R: np.ndarray) -> np.ndarray:
        """0.5 sum_i R[:, i] x hold[:, i], the rotation from the hand's frame to the held one.

        The three cross products at once, each term as np.cross computes it (a_j b_k - a_k b_j) and
        summed in the same order, so the result is the same to the bit; np.cross's per-call cost was
        half of the teacher's solve.
        """
        crosses = R[[1, 2, 0]] * self._hold_rows_201 - R[[2, 0, 1]] * self._hold_rows_120
        return 0.5 * (crosses[:, 0] + crosses[:, 1] + crosses[:, 2])

    def _joint_velocity(self, v_lin: np.ndarray) -> np.ndarray:
        env = self.env
        m, d = env._mj_model, env._mj_data
        mujoco.mj_jacSite(m, d, self._jacp, self._jacr, env._grip_site)
        J = np.vstack([self._jacp[:, env._arm_dof], self._jacr[:, env._arm_dof]])
        err = self._orientation_error(d.site_xmat[env._grip_site].reshape(3, 3))
        w = self.orientation_gain * err
        twist = np.concatenate([v_lin, w])
        weight = self._dls_weight
        JW = J if weight is None else J * weight
        JJt = JW @ J.T + self._damping_eye
        if self.limit_clamp and self.limit_push > 0.0:
            away = self._away_from_limits()
            clamped = away != 0.0
            if clamped.any():
                fixed = np.where(clamped, self.limit_push * away, 0.0)
                free = J * ~clamped  # task columns of the joints still free
                freeW = free if weight is None else free * weight
                rest = freeW.T @ np.linalg.solve(freeW @ free.T + self._damping_eye, twist - J @ fixed)
                return fixed + rest
        qdot = JW.T @ np.linalg.solve(JJt, twist)
        if self.limit_avoidance > 0.0 or self.limit_push > 0.0:
            away = self._away_from_limits()
            qdot += self._null_space(J, JW, JJt) @ (self.limit_avoidance * away) + self.limit_push * away
        return qdot

    def _shoulder_lift(self, v_up: float) -> np.ndarray:
        """Joint velocities that raise the grip site at ``v_up`` (m/s) with the shoulder alone, plus the limit push."""
        env = self.env
        mujoco.mj_jacSite(env._mj_model, env._mj_data, self._jacp, self._jacr, env._grip_site)
        lever = float(self._jacp[2, env._arm_dof][SHOULDER])  # m of height per rad
        qdot = np.zeros(len(env._arm_dof))
        if abs(lever) > 1e-3:
            qdot[SHOULDER] = v_up / lever
        if self.limit_push > 0.0:
            qdot += self.limit_push * self._away_from_limits()
        return qdot

    def _away_from_limits(self) -> np.ndarray:
        """Per joint: 0 outside the margin, rising linearly to 1 at the limit, pointing away from it."""
        env = self.env
        q = env._mj_data.qpos[env._arm_qpos]
        low, high = env._joint_low, env._joint_high
        margin = self.limit_margin * (high - low)
        push_up = np.clip((low + margin - q) / margin, 0.0, 1.0)
        push_down = np.clip((q - (high - margin)) / margin, 0.0, 1.0)
        return push_up - push_down

    @staticmethod
    def _null_space(J: np.ndarray, JW: np.ndarray, JJt: np.ndarray) -> np.ndarray:
        """I - J+ J with the (weighted) damped pseudo-inverse of the task (joint motions that leave the grip site still)."""
        return np.eye(J.shape[1]) - JW.T @ np.linalg.solve(JJt, J)

    def stage_from_state(self, grip: np.ndarray, obj: np.ndarray) -> str:
        """The stage the current state calls for: lift when held, close at the grasp point,
        descend when above it, else approach; fingers closed on nothing reopen (approach/descend)."""
        env = self.env
        left, right = env.finger_contacts()
        gap = float(np.sum(np.abs(env._mj_data.qpos[env._finger_qpos])))
        if left and right:
            squeezing = float(np.max(np.abs(env._mj_data.qvel[env._finger_qvel]))) > self.settled_finger_speed
            if not squeezing or self.env.object_height() > 0.005:
                return "lift" if self.do_lift else "hold"
            return "close"  # fingers still closing on the object: wait for the grip to settle
        grasp_point = np.array([obj[0], obj[1], obj[2] - self.grasp_depth])
        failed = gap < self.closed_gap
        if np.linalg.norm(grip - grasp_point) < self.close_radius and not failed:
            return "close"
        # a cone opening upwards: high above the object a coarse alignment is enough to start down
        # (descending tracks the object's xy anyway); near it the hand must be on target
        above = grip[2] - grasp_point[2]
        if above > -0.005 and np.linalg.norm(grip[:2] - obj[:2]) < self.descend_radius + self.descend_cone * max(above, 0.0):
            return "descend"
        return "approach"

    def __call__(self, obs: np.ndarray | None = None) -> np.ndarray:
        env = self.env
        d = env._mj_data
        grip = d.site_xpos[env._grip_site].copy()
        obj = d.xpos[env._object_body].copy()
        if self.stateless:
            self.stage = self.stage_from_state(grip, obj)
        feed_forward = np.zeros(3)
        if self.track_object and self.stage in ("approach", "descend", "close"):
            self.target_xy = obj[:2].copy()
            feed_forward[:2] = d.qvel[env._object_qvel : env._object_qvel + 2]
        gripper = -1.0
        if self.stage == "approach":
            target = np.array([*self.target_xy, obj[2] + self.approach_height])
            if np.linalg.norm(target - grip) < 0.02 and not self.stateless:
                self.stage = "descend"
        if self.stage == "descend":
            target = np.array([*self.target_xy, obj[2] - self.grasp_depth])
            if self.descend_funnel > 0.0 and self._object_height_m() >= self.funnel_min_object_height:
                off_axis = max(float(np.linalg.norm(grip[:2] - self.target_xy)) - self.funnel_tolerance, 0.0)
                floor = target[2] + min(self.descend_funnel * off_axis, self.funnel_ceiling or self.approach_height)
                target[2] = max(target[2], min(floor, grip[2]))
            if np.linalg.norm(target - grip) < 0.008 and not self.stateless:
                self.stage, self.counter = "close", 0
        if self.stage == "close":
            target = np.array([*self.target_xy, obj[2] - self.grasp_depth])
            gripper = 1.0
            self.counter += 1
            if self.counter >= self.close_steps and not self.stateless:
                self.stage = "lift" if self.do_lift else "hold"
        if self.stage in ("lift", "hold"):
            gripper = 1.0
            z = env.object_rest_z + (self.lift_to if self.stage == "lift" else 0.0)
            target = np.array([grip[0], grip[1], max(z, grip[2]) if self.stage == "lift" else grip[2]])
        v = self.gain * (target - grip)
        speed = np.linalg.norm(v)
        cap = self.speed_cap(float(np.linalg.norm(target - grip)))
        if self.stage == "lift" and self.lift_speed > 0.0:
            cap = min(cap, self.lift_speed)
        if speed > cap:
            v *= cap / speed
        v += feed_forward
        qdot = self._shoulder_lift(v[2]) if self.shoulder_lift and self.stage == "lift" else self._joint_velocity(v)
        vmax = env._law.max_joint_velocity
        arm = np.clip(qdot / vmax, -1.0, 1.0)
        if self.joint_acceleration_limit > 0.0:
            measured = d.qvel[env._arm_dof]
            bound = self.joint_acceleration_limit / env._law.kv
            arm = np.clip((measured + np.clip(arm * vmax - measured, -bound, bound)) / vmax, -1.0, 1.0)
        return np.concatenate([arm, [gripper]])


def nominal_hand_rotation(env: PandaGraspEnv) -> np.ndarray:
    """The grip site's world rotation at the env's ``initial_qpos`` (forward kinematics on a scratch copy)."""
    data = mujoco.MjData(env._mj_model)
    data.qpos[:] = env._mj_data.qpos
    data.qpos[env._arm_qpos] = env.initial_qpos
    mujoco.mj_kinematics(env._mj_model, data)
    return data.site_xmat[env._grip_site].reshape(3, 3).copy()


def run_scripted_episode(env: PandaGraspEnv, policy: ScriptedGrasp | None = None, steps: int | None = None) -> dict:
    """Run one scripted episode through ``env.step`` (robosuite's path); returns success and contact statistics."""
    from rs_panda_grasp.rollout import run_episode

    policy = policy or ScriptedGrasp()
    seen = {"max_height": 0.0, "collisions": 0}

    def watch(step) -> None:
        seen["collisions"] += int(step.info["collision"])
        seen["max_height"] = max(seen["max_height"], step.info["object_height"])

    episode = run_episode(env, policy, max_steps=steps, on_step=watch, robosuite_step=True)
    return {
        "success": episode.success,
        "success_steps": episode.success_steps,
        "first_success_step": episode.first_success,
        "max_object_height": seen["max_height"],
        "collision_steps": seen["collisions"],
        "final_stage": policy.stage,
        "final_info": episode.info or {},
    }
