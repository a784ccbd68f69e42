"""What a step is worth: contacts, collisions, success and the weighted reward terms of a grasp task.

A mixin of :class:`~rs_panda_grasp.tasks.base.PandaGraspEnv`: it reads the MuJoCo ids and masks
that the task's ``_setup_references`` caches, and writes nothing but ``_last_info``.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from rs_panda_grasp import rewards as R
from rs_panda_grasp.tasks import compiled
from rs_panda_grasp.tasks.state import ACTION_DIM, ARM_DOF, GRIPPER

#: An object this far (m) above its rest height counts as lifted off its support: a collision of
#: the *object* with an obstacle counts only then (the authors' code: success at about 1 cm up).
LIFTED_HEIGHT = 0.01

_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL)
_WARN_A, _WARN_B, _WARN_C = (int(w) for w in _WARNINGS)


class GraspScoring:
    """Contacts, success and reward of the current MuJoCo state (robosuite's ``reward`` and ``_check_success`` hooks)."""

    def finger_contacts(self) -> tuple[bool, bool]:
        """(left, right): whether each finger touches the object, from MuJoCo's contact list.

        Each geom carries a code (left finger 1, right finger 2, object 4); a contact's two codes
        sum to 5 exactly for left-finger/object and to 6 for right-finger/object. A plain loop over
        the contact pairs beats numpy's per-call overhead at the dozen contacts a grasp scene has.
        """
        d = self._mj_data
        if d.ncon == 0:
            return False, False
        code = self._contact_code_list
        left = right = False
        for g1, g2 in d.contact.geom.tolist():
            pair = code[g1] + code[g2]
            if pair == 5:
                left = True
            elif pair == 6:
                right = True
        return left, right

    def obstacle_collision(self, object_lifted: bool) -> tuple[str, str] | None:
        """The first (geom, geom) pair where the robot, or the lifted object, touches an obstacle."""
        d = self._mj_data
        if d.ncon == 0 or not self._has_obstacles:
            return None
        obstacle = self._obstacle_list
        hitter = self._robot_or_object_list if object_lifted else self._robot_list
        for g1, g2 in d.contact.geom.tolist():  # a loop over Python lists: see finger_contacts
            if (obstacle[g1] and hitter[g2]) or (obstacle[g2] and hitter[g1]):
                return (self.sim.model.geom_id2name(g1), self.sim.model.geom_id2name(g2))
        return None

    def _count_warnings(self) -> int:
        number = self._warning_numbers  # a view of MuJoCo's warning counters, cached at setup
        return int(number[_WARN_A]) + int(number[_WARN_B]) + int(number[_WARN_C])

    def reward(self, action=None) -> float:
        """Weighted reward of the current state (robosuite hook)."""
        return self._evaluate(np.zeros(ACTION_DIM) if action is None else np.asarray(action, dtype=np.float64))[0]

    def _check_success(self) -> bool:
        """Both fingers touch the object and it is ``lift_height`` above its rest height (robosuite hook)."""
        left, right = self.finger_contacts()
        return self._is_success(left, right, self.object_height())

    def _is_success(self, left: bool, right: bool, height: float) -> bool:
        """The task's success, one rule for the hook and the per-step scoring: grasped by both pads, lifted."""
        return bool(left and right and height > self.lift_height)

    @property
    def reward_scale(self) -> float:
        """Largest per-step reward of the current weights (robosuite's GymWrapper reads it)."""
        lift = sum(w for k, w in self.reward_weights.items() if R.TERM_PHASE[k] == R.LIFT and w > 0)
        reach = sum(w for k, w in self.reward_weights.items() if R.TERM_PHASE[k] == R.REACH and w > 0)
        return float(max(lift, reach))

    def object_height(self) -> float:
        """Object height above its rest height, metres."""
        return float(self._object_xpos_view[2] - self.object_rest_z)

    def _evaluate(self, action: np.ndarray) -> tuple[float, dict]:
        s = self.state_vector()
        # the distance, the band flags, the two mean |.| and qacc's finiteness in one compiled call
        near_limit = np.empty(ARM_DOF, dtype=bool)  # info keeps it: a fresh array every step
        distance, mean_abs_qacc, mean_abs_velocity, qacc_finite = compiled.reward_inputs(
            s, self._qacc_view, self._arm_qacc_view, self._arm_qpos_view, self._joint_low, self._joint_high, self._joint_band, near_limit
        )
        unstable = self._count_warnings() > self._warning_count or not qacc_finite
        left, right = self.finger_contacts()
        height = self.object_height()
        grasped = left and right
        success = self._is_success(left, right, height)
        phase = R.LIFT if distance < self.lift_switch_distance else R.REACH
        grip = float(action[GRIPPER])
        collision = self.obstacle_collision(object_lifted=height > LIFTED_HEIGHT)
        r_d = R.distance_reward(distance, self.distance_scale)
        r_v = R.velocity_reward_of_mean(mean_abs_velocity, distance, self.velocity_radius)
        values = (  # in rewards.TERM_NAMES order
            r_d,  # reach_distance
            r_v,  # reach_velocity
            R.gripper_open_reward(grip),  # reach_gripper_open
            r_d,  # lift_distance
            r_v,  # lift_velocity
            R.gripper_close_reward(grip),  # lift_gripper_close
            R.contact_reward(left, right),  # lift_contact
            R.success_reward(success),  # lift_success
            R.lift_height_reward(grasped, height, self.lift_height),  # lift_height
            R.joint_limit_penalty(near_limit),  # joint_limits
            R.smoothness_penalty_of_mean(mean_abs_qacc),  # smoothness
            R.collision_penalty(collision is not None),  # collision
        )
        total, gated = self._weighted_sum(values, phase)
        if unstable or not math.isfinite(total):
            total = 0.0
        info = {
            "terms": gated,
            "phase": phase,
            "success": success,
            "left_finger_contact": left,
            "right_finger_contact": right,
            "grasped": grasped,
            "distance": distance,
            "object_height": height,
            "joints_near_limit": near_limit,
            "mean_abs_qacc": mean_abs_qacc,
            "collision": collision is not None,
            "collision_pair": collision,
            "sim_unstable": bool(unstable),
        }
        self._last_info = info
        return float(total), info
