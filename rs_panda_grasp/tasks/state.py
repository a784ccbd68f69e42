"""The task's state and action vectors: layout and sizes, named once."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Mapping
from typing import Any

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
#: Where ``state_vector`` writes each block (quaternions: robosuite's x, y, z, w, so w goes last).
SIN, COS, QVEL = STATE_LAYOUT["joint_pos_sin"], STATE_LAYOUT["joint_pos_cos"], STATE_LAYOUT["joint_vel"]
FINGERS, EEF, OBJECT = STATE_LAYOUT["gripper_qpos"], STATE_LAYOUT["eef_pos"], STATE_LAYOUT["object_pos"]
LINVEL, ANGVEL, TO_OBJECT = STATE_LAYOUT["eef_linvel"], STATE_LAYOUT["eef_angvel"], STATE_LAYOUT["gripper_to_object_pos"]
EEF_QUAT_XYZ = slice(STATE_LAYOUT["eef_quat"].start, STATE_LAYOUT["eef_quat"].stop - 1)
EEF_QUAT_W = STATE_LAYOUT["eef_quat"].stop - 1
OBJECT_QUAT_XYZ = slice(STATE_LAYOUT["object_quat"].start, STATE_LAYOUT["object_quat"].stop - 1)
OBJECT_QUAT_W = STATE_LAYOUT["object_quat"].stop - 1
OBJECT_QUAT = STATE_LAYOUT["object_quat"]
#: The object quaternion of every object at rest on the table (x y z w), which the state reads with
#: ``observe_object_orientation=False``.
UPRIGHT_QUAT_XYZW = (0.0, 0.0, 0.0, 1.0)


def observes_object_orientation(env_options: Mapping[str, Any] | None) -> bool:
    """Whether a policy trained with these task options saw the object's orientation (``observe_object_orientation``).

    A policy trained without it is fed the upright quaternion wherever it runs (evaluation on another task, video,
    the exported graph): the real one would be an input it never saw.
    """
    return bool((env_options or {}).get("observe_object_orientation", True))


def hide_object_orientation(state: Any) -> None:
    """Write the upright quaternion into ``state``'s object-orientation entries, in place (the last axis is the state's)."""
    state[..., OBJECT_QUAT] = UPRIGHT_QUAT_XYZW


#: The grip site's linear then angular velocity: the 6 numbers r_v reads.
EEF_VELOCITY = slice(STATE_LAYOUT["eef_linvel"].start, STATE_LAYOUT["eef_angvel"].stop)

#: The action: 7 joint velocities in [-1, 1] (scaled by the controller's maximum), then the gripper.
ARM_DOF = 7
ACTION_DIM = ARM_DOF + 1
#: Index of the gripper command in the action: -1 opens, +1 closes.
GRIPPER = ARM_DOF
#: Finger joint positions (m) of the open gripper, left and right: where a reset puts them.
OPEN_FINGER_QPOS = (0.04, -0.04)
