"""How far a stage moves the 6 cm cube before it lifts it: per episode (6 cm cube on R, from q0, seeds 424242+), the
cube's largest tilt (degrees from upright) and largest yaw (degrees about the vertical) and how far it slid (cm) before it
first rises 2 cm above its rest, or over the whole episode when it never does; then these split by success.

    python docs/results/blind_cube2/smoothing_anatomy/cube_motion.py STAGE_DIR [EPISODES]

The question: does a stage blind to the object's orientation miss the cube after pushing it around?
"""
import sys

import numpy as np

from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode

RISE = 0.02  # m above its rest: the lift has begun


def angles(quat_xyzw: np.ndarray) -> tuple[float, float]:
    """Tilt (angle of the body z axis from the world z) and yaw (heading of the body x axis), degrees."""
    x, y, z, w = quat_xyzw
    zz = 1 - 2 * (x * x + y * y)
    tilt = np.degrees(np.arccos(np.clip(zz, -1.0, 1.0)))
    yaw = np.degrees(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    yaw = (yaw + 45.0) % 90.0 - 45.0  # a cube's faces repeat every 90 degrees
    return float(tilt), float(yaw)


def main(stage_dir: str, episodes: int) -> None:
    env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
    policy = policies.load(stage_dir)
    rows = []
    for seed in range(424242, 424242 + episodes):
        track = {"tilt": 0.0, "yaw": 0.0, "slide": 0.0, "rest": None, "risen": False}

        def on_step(step) -> None:
            pos = np.array(env._object_xpos_view, dtype=float)
            quat = np.array(env._object_xquat_view, dtype=float)  # w x y z (MuJoCo)
            if track["rest"] is None:
                track["rest"] = pos.copy()
            if track["risen"]:
                return
            if pos[2] - track["rest"][2] > RISE:
                track["risen"] = True
                return
            tilt, yaw = angles(np.array([quat[1], quat[2], quat[3], quat[0]]))
            track["tilt"] = max(track["tilt"], tilt)
            track["yaw"] = max(track["yaw"], abs(yaw))
            track["slide"] = max(track["slide"], 100 * float(np.linalg.norm(pos[:2] - track["rest"][:2])))

        episode = run_episode(env, policy, seed, on_step=on_step)
        rows.append((seed, episode.success, track["tilt"], track["yaw"], track["slide"]))
        print(f"{seed} {'lift' if episode.success else 'MISS'} tilt {track['tilt']:5.1f} yaw {track['yaw']:5.1f} slide {track['slide']:4.1f} cm", flush=True)
    for label, want in (("lifted", True), ("missed", False)):
        part = [r for r in rows if r[1] == want]
        if part:
            a = np.array([r[2:] for r in part])
            print(f"{label} {len(part)}: median tilt {np.median(a[:, 0]):.1f}, yaw {np.median(a[:, 1]):.1f}, slide {np.median(a[:, 2]):.1f} cm;"
                  f" yaw > 10 deg in {int((a[:, 1] > 10).sum())}, slide > 1 cm in {int((a[:, 2] > 1).sum())}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 100)
