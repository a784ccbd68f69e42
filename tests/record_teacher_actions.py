"""Record the scripted teacher's actions along seeded episodes (run once, before a change to the teacher).

    OMP_NUM_THREADS=1 python tests/record_teacher_actions.py [OUT]    -> tests/data/teacher_actions.npz

Each teacher of ``TEACHERS`` (the stateful script, and the stateless teachers of
configs/recommended.yaml's stages, plus the limit-clamped solve) acts for STEPS steps in the
any-object scene (or the obstacle scene) from a seeded start on R; per step it stores the action.
``test_teacher_actions.py`` replays the same episodes with the current teacher and demands the
same actions bit for bit, both with one BLAS thread: a faster teacher is proven to compute what
the recorded one did.
"""

from __future__ import annotations

import pathlib

import numpy as np

STEPS = 400
PATH = pathlib.Path(__file__).parent / "data" / "teacher_actions.npz"
OPTIONS = {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02}
SMOOTHING = {"limit_push": 2.0, "descend_funnel": 4.0, "lift_to": 0.4, "approach_height": 0.03, "descend_cone": 0.6,
             "max_speed": 0.25, "brake_deceleration": 2.0, "joint_acceleration_limit": 4.0, "lift_speed": 0.2,
             "upper_arm_roll_weight": 0.1, "forearm_roll_weight": 0.2, "shoulder_lift": True}
#: name: (task, env seeds, stateless, teacher options)
TEACHERS: dict[str, tuple[str, tuple[int, ...], bool, dict]] = {
    "stateful": ("PandaGraspAnyObject", (0, 1), False, {}),
    "base": ("PandaGraspAnyObject", (2, 3, 4, 5), True, {"limit_push": 2.0, "descend_funnel": 4.0}),
    "smoothing": ("PandaGraspAnyObject", (6, 7, 8, 9), True, SMOOTHING),
    "clamped": ("PandaGraspAnyObject", (10, 11), True, {"limit_push": 2.0, "limit_clamp": True, "upper_arm_roll_weight": 0.5}),
    "avoidance": ("PandaGraspAnyObject", (12,), True, {"limit_avoidance": 1.0, "track_object": True}),
    "obstacles": ("PandaGraspObstacles", (13, 14), True, {"limit_push": 2.0, "descend_funnel": 4.0, "lift_to": 0.13, "approach_height": 0.05,
                                                          "max_speed": 0.25, "brake_deceleration": 2.0, "joint_acceleration_limit": 6.0}),
}


def teacher_actions(name: str, seed: int) -> np.ndarray:
    """The teacher's actions over STEPS steps of one seeded episode, the teacher acting."""
    from rs_panda_grasp.gym_env import GraspGymEnv
    from rs_panda_grasp.scripted import ScriptedGrasp, nominal_hand_rotation

    task, _, stateless, options = TEACHERS[name]
    env = GraspGymEnv(task=task, **({"object_xy_range": [0.0, 0.0], "joint_noise": 0.02} if task == "PandaGraspObstacles" else OPTIONS))
    env.reset(seed=seed)
    script = ScriptedGrasp(hold_rotation=nominal_hand_rotation(env.env), stateless=stateless, **options)
    script.reset(env.env)
    actions = []
    for _ in range(STEPS):
        action = script()
        actions.append(action)
        env.step(action)
    env.close()
    return np.array(actions)


def main(path: pathlib.Path = PATH) -> None:
    data = {f"{name}/{seed}": teacher_actions(name, seed) for name, (_, seeds, _, _) in TEACHERS.items() for seed in seeds}
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **data)
    print(f"wrote {path} ({len(data)} episodes x {STEPS} steps)")


if __name__ == "__main__":
    import sys

    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else PATH)
