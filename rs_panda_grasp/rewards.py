"""Reward terms of the paper (Eq. 1-7) as small pure functions, combined by named weights.

Every term is a plain function of quantities measured in the simulation. The task
computes each of them every step, gates the phase-specific ones by the current phase
(``reach_*`` terms count only in the reach phase, ``lift_*`` terms only in the lift
phase) and sums ``weight * term`` over the ``reward`` mapping given at construction,
the way MuJoCo Playground combines ``reward_config.scales``. ``info`` carries each
(gated, unweighted) term so that every one can be logged.

Scales are chosen so that the weight *is* the paper's coefficient: the contact term is
1 when both fingers touch and its default weight is the paper's 0.5; the collision term
is -1 on contact and its weight is the paper's 5.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

import numpy as np

REACH, LIFT = "reach", "lift"


def distance_reward(distance: float, scale: float) -> float:
    """r_d = 1 - tanh(scale * |p_grip - p_obj|): the paper writes scale 1, the authors' code 10."""
    return 1.0 - math.tanh(scale * distance)


def velocity_reward(ee_velocity: np.ndarray, distance: float, radius: float) -> float:
    """r_v = 1 - tanh(mean |v_ee|) over the 6 Cartesian components, only within ``radius`` of the object."""
    return velocity_reward_of_mean(float(np.add.reduce(np.abs(ee_velocity))) / len(ee_velocity), distance, radius)


def velocity_reward_of_mean(mean_abs_velocity: float, distance: float, radius: float) -> float:
    """r_v from mean |v_ee| already computed (the task computes it with the step's other reductions)."""
    if distance >= radius:
        return 0.0
    return 1.0 - math.tanh(mean_abs_velocity)


def gripper_open_reward(grip_action: float) -> float:
    """r_g of the reach phase: |a_grip| when the command opens (a_grip < 0)."""
    return -grip_action if grip_action < 0.0 else 0.0


def gripper_close_reward(grip_action: float) -> float:
    """r_g of the lift phase: a_grip when the command closes (a_grip > 0)."""
    return grip_action if grip_action > 0.0 else 0.0


def contact_reward(left_finger_contact: bool, right_finger_contact: bool) -> float:
    """r_c: 1 when both fingers touch the object (MuJoCo contacts); the paper's 0.5 is the weight."""
    return 1.0 if (left_finger_contact and right_finger_contact) else 0.0


def success_reward(success: bool) -> float:
    """r_s: 1 while the object is grasped and lifted; the paper's 2 is the weight."""
    return 1.0 if success else 0.0


def lift_height_reward(grasped: bool, height: float, lift_height: float) -> float:
    """Dense lift shaping (ours, not the paper's): the fraction of ``lift_height`` gained while grasped.

    The paper pays nothing between "both fingers touch" and "lifted 0.1 m", so a policy that
    has found the grasp sees no gradient towards lifting it.
    """
    if not grasped:
        return 0.0
    return min(max(height / lift_height, 0.0), 1.0)


def joint_limit_proximity(q: np.ndarray, low: np.ndarray, high: np.ndarray, tolerance: float) -> np.ndarray:
    """Per-joint flag of Eq. 5: True where min(q - low, high - q) < tolerance * (high - low).

    The tolerance is measured as the distance to the *nearer* limit against a fraction of the
    joint's *range* (strictly less: a joint exactly on the band edge is not flagged). The paper
    writes |q_lim - q| < tol |q_lim|, a band relative to the limit's magnitude; on the Panda
    that is 0.43 rad at joint 1's +-2.90 limits but 0.003 rad at joint 6's lower limit (-0.0175)
    and 0.01 rad at joint 4's upper limit (-0.07), so it would never fire at limits near zero.
    Against the range, tol = 15% gives every joint a band in proportion to its travel: 0.87 rad
    (joints 1, 3, 5, 7), 0.53 (joint 2), 0.45 (joint 4), 0.57 (joint 6). At the authors' q0,
    joint 4 sits 0.454 rad from its lower limit, just outside its band.

    The reference form: the task's step flags joints in compiled code (``tasks/compiled.py``
    ``reward_inputs``, band from :func:`joint_limit_band`) and evaluation uses :func:`inside_band`;
    tests check that code against ``inside_band`` (tests/test_observation.py), ``inside_band``
    against this (tests/test_rewards.py), and judge the task's starts by this (tests/test_evaluate.py).
    """
    return inside_band(q, low, high, joint_limit_band(low, high, tolerance))


def inside_band(q: np.ndarray, low: np.ndarray, high: np.ndarray, band: np.ndarray) -> np.ndarray:
    """``joint_limit_proximity`` with the band precomputed (the task computes it once, not every step)."""
    return ((q - low) < band) | ((high - q) < band)


def joint_limit_band(low: np.ndarray, high: np.ndarray, tolerance: float) -> np.ndarray:
    """Width of each joint's limit band (rad): ``tolerance`` of its range (see ``joint_limit_proximity``)."""
    return tolerance * (high - low)


def joint_limit_penalty(near_limit: np.ndarray) -> float:
    """p_red = -1 per joint inside the limit band."""
    return -float(np.count_nonzero(near_limit))


def mean_abs(x: np.ndarray) -> float:
    """mean |x|, without np.mean's Python wrapper.

    The reference form: the task's step takes its means in compiled code (``tasks/compiled.py``
    ``reward_inputs``), and tests/test_observation.py checks those against this.
    """
    return float(np.add.reduce(np.abs(x))) / len(x)


def smoothness_penalty(qacc: np.ndarray) -> float:
    """p_sm = -tanh(mean |qddot|) over the arm joints (Eq. 6), qddot from MuJoCo's ``qacc``.

    The reference form: the task calls :func:`smoothness_penalty_of_mean` on its compiled mean, and
    tests/test_rewards.py checks that path against this.
    """
    return smoothness_penalty_of_mean(mean_abs(qacc))


def smoothness_penalty_of_mean(mean_abs_qacc: float) -> float:
    """p_sm from mean |qddot| already computed (the task logs that mean too)."""
    return -math.tanh(mean_abs_qacc)


def collision_penalty(collided: bool) -> float:
    """p_oa: -1 on a collision with an obstacle; the paper's 5 is the weight (Eq. 7)."""
    return -1.0 if collided else 0.0


#: Phase in which each term counts (None: every step).
TERM_PHASE: dict[str, str | None] = {
    "reach_distance": REACH,
    "reach_velocity": REACH,
    "reach_gripper_open": REACH,
    "lift_distance": LIFT,
    "lift_velocity": LIFT,
    "lift_gripper_close": LIFT,
    "lift_contact": LIFT,
    "lift_success": LIFT,
    "lift_height": LIFT,
    "joint_limits": None,
    "smoothness": None,
    "collision": None,
}

#: The paper's baseline reward (Eq. 1-4): penalties off.
BASELINE_WEIGHTS: dict[str, float] = {
    "reach_distance": 0.6,
    "reach_velocity": 0.3,
    "reach_gripper_open": 0.1,
    "lift_distance": 1.0,
    "lift_velocity": 1.0,
    "lift_gripper_close": 0.1,
    "lift_contact": 0.5,
    "lift_success": 2.0,
}

#: The paper's weights of the performance penalties (Eq. 5-7), for curriculum stages.
PENALTY_WEIGHTS: dict[str, float] = {"joint_limits": 1.0, "smoothness": 1.0, "collision": 5.0}

TERM_NAMES: tuple[str, ...] = tuple(TERM_PHASE)


def yaml_number_hint(value: object) -> str:
    """For a string that YAML 1.1 did not read as a number (``1e-3``: no dot), how to write it; else ""."""
    if isinstance(value, str) and re.fullmatch(r"[-+]?[0-9]+[eE][-+]?[0-9]+", value):
        return f" (YAML reads {value} as a string; write it with a dot, e.g. {value.replace('e', '.0e', 1).replace('E', '.0E', 1)})"
    return ""


def validate_weights(weights: Mapping[str, float]) -> dict[str, float]:
    """Check a ``reward`` mapping: known term names and finite numeric weights."""
    if not isinstance(weights, Mapping):
        raise TypeError(f"reward must be a mapping of term name to weight, got {type(weights).__name__}")
    out: dict[str, float] = {}
    for name, weight in weights.items():
        if name not in TERM_PHASE:
            raise ValueError(f"unknown reward term {name!r}; valid terms: {', '.join(TERM_NAMES)}")
        if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not math.isfinite(weight):
            raise ValueError(f"reward weight for {name!r} must be a finite number, got {weight!r}{yaml_number_hint(weight)}")
        out[name] = float(weight)
    return out


class WeightedSum:
    """:func:`combine` for one weight mapping, its lookups done once: the task's per-step path.

    Called with the term values in ``TERM_NAMES`` order, it returns what ``combine`` returns for
    the same terms (tests/test_rewards.py checks the two agree).
    """

    def __init__(self, weights: Mapping[str, float]) -> None:
        self.weights = {name: float(weights.get(name, 0.0)) for name in TERM_NAMES}
        self._gates = {
            phase: tuple(TERM_PHASE[name] is None or TERM_PHASE[name] == phase for name in TERM_NAMES) for phase in (REACH, LIFT)
        }
        self._w = tuple(self.weights.values())

    def __call__(self, values: tuple[float, ...], phase: str) -> tuple[float, dict[str, float]]:
        gated = [v if g else 0.0 for v, g in zip(values, self._gates[phase])]
        total = 0.0
        for w, v in zip(self._w, gated):
            total += w * v
        return total, dict(zip(TERM_NAMES, gated))


def combine(terms: Mapping[str, float], weights: Mapping[str, float], phase: str) -> tuple[float, dict[str, float]]:
    """Gate terms by phase and return (sum of weight * term, the gated terms).

    The reference form: the task's per-step path is :class:`WeightedSum`, which tests/test_rewards.py
    checks against this for every phase and many weightings.
    """
    gated: dict[str, float] = {}
    total = 0.0
    for name, value in terms.items():
        term_phase = TERM_PHASE[name]
        value = value if (term_phase is None or term_phase == phase) else 0.0
        gated[name] = value
        total += weights.get(name, 0.0) * value
    return total, gated
