"""The per-step copies and small reductions of the state and the reward's inputs, compiled (numba).

Each is a handful of numpy calls on 2- to 15-element arrays, where numpy's per-call overhead is the
whole cost: ~10 us an env step on a 2-core EPYC. The kernels do the same operations in the same
order (sums left to right, as numpy's reduction does below 8 elements), so the state and the reward
are the numpy code's bit for bit (``tests/test_observation.py``, ``tests/test_recorded_trajectories.py``).
The transcendental functions stay with numpy and ``math``: their last bit is the library's.

Indices follow ``tasks/state.py``'s ``STATE_LAYOUT`` (checked at import below).
"""

from __future__ import annotations

import math

from numba import njit

from rs_panda_grasp.tasks.state import STATE_LAYOUT

assert [(s.start, s.stop) for s in STATE_LAYOUT.values()] == [
    (0, 7), (7, 14), (14, 21), (21, 23), (23, 26), (26, 30), (30, 33), (33, 36), (36, 39), (39, 43), (43, 46)
], "tasks/compiled.py hard-codes the state layout: update assemble_state"


@njit(cache=True, nogil=True)
def assemble_state(s, qvel, fingers, eef, eef_quat_wxyz, velocity_rot_lin, obj, obj_quat_wxyz):  # pragma: no cover - compiled
    """Everything of the 46-dim state but sin q and cos q (quaternions reordered to x, y, z, w)."""
    for j in range(7):
        s[14 + j] = qvel[j]
    s[21] = fingers[0]
    s[22] = fingers[1]
    for j in range(3):
        s[23 + j] = eef[j]
        s[26 + j] = eef_quat_wxyz[1 + j]
        s[30 + j] = velocity_rot_lin[3 + j]
        s[33 + j] = velocity_rot_lin[j]
        s[36 + j] = obj[j]
        s[39 + j] = obj_quat_wxyz[1 + j]
        s[43 + j] = eef[j] - obj[j]
    s[29] = eef_quat_wxyz[0]
    s[42] = obj_quat_wxyz[0]


@njit(cache=True, nogil=True)
def _mean_abs(x):  # pragma: no cover - compiled
    total = 0.0
    for v in x:
        total += abs(v)
    return total / x.shape[0]


@njit(cache=True, nogil=True)
def reward_inputs(s, qacc, arm_qacc, q, low, high, band, near):  # pragma: no cover - compiled
    """(grip-object distance, mean |arm qddot|, mean |grip-site twist|, qacc finite); ``near[j]``: joint j in its limit band."""
    dx, dy, dz = s[43], s[44], s[45]
    distance = math.sqrt(dx * dx + dy * dy + dz * dz)
    for j in range(q.shape[0]):
        near[j] = (q[j] - low[j]) < band[j] or (high[j] - q[j]) < band[j]
    finite = True
    for v in qacc:
        if not math.isfinite(v):
            finite = False
    return distance, _mean_abs(arm_qacc), _mean_abs(s[30:36]), finite


@njit(cache=True, nogil=True)
def set_finger_targets(ctrl, finger_act, closed, span, grip_action):  # pragma: no cover - compiled
    """``ctrl[finger_act] = closed + (1 - a) / 2 * span``, ``a`` the gripper command clipped to [-1, 1] (finger_targets)."""
    grip = min(1.0, max(-1.0, grip_action))
    scale = 0.5 * (1.0 - grip)
    for j in range(finger_act.shape[0]):
        ctrl[finger_act[j]] = closed[j] + scale * span[j]
