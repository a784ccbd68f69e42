"""What goes beside an exported policy (``<file>.json``): everything a robot-side controller must reproduce.

Why each part is there: a review done as a real-cell engineer found that the policy's actions change
by up to 2 (of a range of 2) when one input convention is flipped (a quaternion's sign, a finger's
sign). It also found that the frames, the units, and the torque law the references drive could not
be recovered from the old file. So every number below is read from the task's own MuJoCo model when
the file is exported, not written out by hand. The Franka constants carry their source.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from rs_panda_grasp.franka import FRANKA_MAX_JOINT_TORQUE, FRANKA_MAX_TORQUE_RATE
from rs_panda_grasp.tasks.state import ACTION_DIM, STATE_DIM, STATE_LAYOUT, observes_object_orientation

#: Version 2 added frames, blocks, interface, limits, start, gripper, observation_errors and stop.
FORMAT_VERSION = 2
#: libfranka's default end-effector frame for the Franka Hand (``F_T_EE``): 0.1034 m along the flange's z and
#: turned -45 deg about it. The flange is 0.107 m along joint 7's frame z (Franka's DH table,
#: frankaemika.github.io/docs/control_parameters.html).
FRANKA_FLANGE_Z_M = 0.107
FRANKA_HAND_TCP_Z_M = 0.1034
FRANKA_HAND_TCP_YAW_DEG = -45.0

BLOCKS = {
    "joint_pos_sin": ("1", "sin of the 7 arm joint angles (rad), joints 1-7"),
    "joint_pos_cos": ("1", "cos of the same angles"),
    "joint_vel": ("rad/s", "arm joint velocities, joints 1-7"),
    "gripper_qpos": ("m", "finger joint positions, left then right: (+0.04, -0.04) open, (0, 0) closed; from a "
                          "Franka Hand's width w: (w/2, -w/2)"),
    "eef_pos": ("m", "grip site position, world frame"),
    "eef_quat": ("1", "grip site orientation, world frame, (x, y, z, w): mujoco.mju_mat2Quat of its rotation matrix, "
                      "reordered; its sign is that function's (w may be negative, and the sign may switch between "
                      "branches): compute it with the same function from the measured rotation"),
    "eef_linvel": ("m/s", "grip site linear velocity, world frame"),
    "eef_angvel": ("rad/s", "grip site angular velocity, world frame"),
    "object_pos": ("m", "object body origin, world frame (a box's or cylinder's centre; the screwdriver's body frame)"),
    "object_quat": ("1", "object orientation, world frame, (x, y, z, w); (0, 0, 0, 1) at rest as placed; "
                         "keep the hemisphere of the previous reading"),
    "gripper_to_object_pos": ("m", "eef_pos - object_pos"),
}


def _pose_in(parent_pos: np.ndarray, parent_mat: np.ndarray, pos: np.ndarray, mat: np.ndarray) -> tuple[list, list, float]:
    """``pos, mat`` in the parent's frame: position, quaternion (x, y, z, w), and its yaw about the parent's z (deg)."""
    r_parent = parent_mat.reshape(3, 3)
    rel_pos = r_parent.T @ (pos - parent_pos)
    rel_mat = r_parent.T @ mat.reshape(3, 3)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rel_mat.reshape(-1))
    yaw = float(np.degrees(np.arctan2(rel_mat[1, 0], rel_mat[0, 0])))
    return rel_pos.round(6).tolist(), [*quat[1:].round(6).tolist(), round(float(quat[0]), 6)], round(yaw, 3)


def metadata(source: Path, stage_config: dict[str, Any], clip_obs: float | None = None) -> dict[str, Any]:
    """The JSON beside an exported policy, read from the stage's task built as it trained."""
    import rs_panda_grasp  # noqa: F401
    from rs_panda_grasp.gym_env import make_task, split_options

    env_name = stage_config.get("env", "PandaGraspCube")
    all_options = dict(stage_config.get("env_options") or {})
    options, _ = split_options(all_options)
    env = make_task(env_name, options)
    try:
        env.reset()
        model, data = env.sim.model._model, env.sim.data._data
        law = env._law
        arm_dofs = law.dof
        arm_joints = [int(np.flatnonzero(model.jnt_dofadr == dof)[0]) for dof in arm_dofs]
        fingers = [a for a in range(model.nu) if a not in set(law.actuators.tolist())]
        base = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "robot0_base")
        link7 = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "robot0_link7")
        grip = env._grip_site
        site_pos, site_quat, site_yaw = _pose_in(data.xpos[link7], data.xmat[link7], data.site_xpos[grip], data.site_xmat[grip])
        q0 = env.initial_qpos.tolist()
        at_q0 = mujoco.MjData(model)
        at_q0.qpos[model.jnt_qposadr[arm_joints]] = q0
        mujoco.mj_forward(model, at_q0)
        inertia = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, inertia, at_q0.qM)
        armature_share = (model.dof_armature[arm_dofs] / np.diag(inertia)[arm_dofs]).round(3).tolist()
        travel = float(np.abs(model.actuator_ctrlrange[fingers]).max()) if fingers else float("nan")
        finger_force = float(np.abs(model.actuator_forcerange[fingers]).max()) if fingers else float("nan")
        soft_kv = sorted(set(law.kv.tolist()))[:2]
        clip_text = ", ".join(f"{hi:g}" for hi in model.actuator_ctrlrange[law.actuators, 1])
        info = {
            "format_version": FORMAT_VERSION,
            "source_checkpoint": str(Path(source).resolve()),
            "algo": stage_config.get("algo"),
            "input": {
                "name": "state",
                "shape": ["batch", STATE_DIM],
                "dtype": "float32",
                "layout": {k: [v.start, v.stop] for k, v in STATE_LAYOUT.items()},
                "blocks": {k: {"slice": [v.start, v.stop], "unit": BLOCKS[k][0], "meaning": BLOCKS[k][1]}
                           for k, v in STATE_LAYOUT.items()},
                "frames": "world frame; quaternions (x, y, z, w); velocities of the grip site",
                "normalisation": "included (the checkpoint's running mean and variance; the normalised input clipped)",
                "clip": clip_obs,
                "object_orientation": ("read from the input" if observes_object_orientation(options) else
                                       "ignored: trained with observe_object_orientation false, the graph feeds the "
                                       "upright quaternion (0, 0, 0, 1); only the object's position is needed"),
            },
            "frames": {
                "world": "z up, gravity -z; the table's top at table_top_z",
                "robot_base_position_m": data.xpos[base].round(6).tolist(),
                "robot_base_quaternion_xyzw": [*data.xquat[base][1:].round(6).tolist(), round(float(data.xquat[base][0]), 6)],
                "table_top_z_m": float(env.table_top_z),
                "grip_site_in_link7": {"position_m": site_pos, "quaternion_xyzw": site_quat, "yaw_about_z_deg": site_yaw},
                "franka_hand_default_ee_in_link7": {"position_m": [0.0, 0.0, FRANKA_FLANGE_Z_M + FRANKA_HAND_TCP_Z_M],
                                                    "yaw_about_z_deg": FRANKA_HAND_TCP_YAW_DEG,
                                                    "note": "libfranka's F_T_EE for the Franka Hand: not the grip site; "
                                                            "transform O_T_EE to the grip site before filling eef_pos/eef_quat"},
            },
            "output": {
                "name": "action",
                "shape": ["batch", ACTION_DIM],
                "range": [-1.0, 1.0],
                "arm": "entries 0-6: reference joint velocities = action * max_joint_velocity (rad/s)",
                "max_joint_velocity": law.max_joint_velocity.tolist(),
                "gripper": "entry 7: absolute finger position command, -1 fully open, +1 fully closed",
            },
            "gripper": {
                "finger_target_m": (f"each finger at {travel / 2:g} (1 - a) m from closed (a the entry 7 command): {travel:g} open, "
                                    "0 closed (controllers/joint_velocity.py finger_targets)"),
                "actuators": [{"kp": float(model.actuator_gainprm[a, 0]), "ctrl_range_m": model.actuator_ctrlrange[a].tolist(),
                               "force_range_n": model.actuator_forcerange[a].tolist()} for a in fingers],
                "on_a_franka_hand": "one mapping is a threshold (close when a > 0) on the Hand's grasp()/move(); the "
                                    f"simulated fingers close under a {finger_force:g} N force limit each",
            },
            "control": {
                "policy_rate_hz": float(env.control_freq),
                "physics_rate_hz": 1.0 / env.model_timestep,
                "reference_interpolation": "linear between policy steps, reaching the new command at the end of the interval",
                "law": "tau = M(q) kv (qdot_ref - qdot) + c(q, qdot) + g(q) - qfrc_passive + frictionloss tanh(qdot_ref / "
                       "friction_smoothing), clipped to torque_clip",
                "kv": law.kv.tolist(),
                "frictionloss": np.asarray(law.frictionloss).tolist(),
                "friction_smoothing": float(law.friction_smoothing),
                "joint_damping": model.dof_damping[arm_dofs].tolist(),
                "armature": model.dof_armature[arm_dofs].tolist(),
                "torque_clip": model.actuator_ctrlrange[law.actuators].tolist(),
            },
            "interface": {
                "as_trained": "the policy was trained with the law above driving the joints, so run the same law: on "
                              "libfranka's torque interface send tau_d = M(q) kv (qdot_ref - qdot) + coriolis(q, qdot) "
                              "(its Torques exclude gravity and friction, which the robot adds)",
                "caveats": [f"the simulated M(q) includes the armature above ({armature_share} of its diagonal at q0, "
                            "joints 1-7): compare libfranka's model.mass() with it before reusing kv, since a mass "
                            "matrix without those terms gives the same kv a softer loop",
                            "deploy_check reports tau_d's magnitude and rate against Franka's limits "
                            f"({FRANKA_MAX_JOINT_TORQUE.tolist()} N m, {FRANKA_MAX_TORQUE_RATE:g} N m/s)",
                            f"on the joint-velocity interface Franka tracks qdot_ref tightly: the joints with the softest "
                            f"gains (kv {', '.join(f'{k:g}' for k in soft_kv)}) then move far more than in training",
                            f"training clipped the law at torque_clip ({clip_text} N m), not at Franka's "
                            f"{FRANKA_MAX_JOINT_TORQUE.tolist()} N m: deploy_check compares with Franka's"],
            },
            "joint_limits_rad": model.jnt_range[arm_joints].tolist(),
            "start": {
                "q0": q0,
                "joint_noise": float(options.get("joint_noise", 0.0)),
                "rule": "q = q0 + u * joint_noise * (high - low), u ~ U(-1, 1) per joint; at rest; fingers open",
                "object_xy_range_m": np.asarray(options.get("object_xy_range", [0.0, 0.0]), dtype=float).reshape(-1).tolist(),
            },
            "stop": f"episodes last {env.horizon} policy steps; the policy never learned to stop, so its references need "
                    "not be zero then: ramp qdot_ref to 0 within Franka's acceleration and jerk limits to end a motion, "
                    "then hold the position: the law at qdot_ref = 0 is a damper with the soft gains above, so the "
                    "softest joints coast on and the arm sags under a held object (deploy_check's stop measures it)",
            "q0": q0,
            "env": env_name,
            "env_options": options,
            "observation_errors": all_options.get("observation_errors"),
        }
    finally:
        env.close()
    return info
