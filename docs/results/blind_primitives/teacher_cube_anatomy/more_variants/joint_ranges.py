"""How far each arm joint moves in a smoothing-teacher episode on the 6 cm cube on R (20 episodes, seeds 31337-31356), and the largest action it is sent.

    python docs/results/blind_primitives/teacher_cube_anatomy/more_variants/joint_ranges.py > .../joint_ranges.txt
"""
import numpy as np
from rs_panda_grasp import policies
from rs_panda_grasp.gym_env import make_task
from rs_panda_grasp.rollout import run_episode
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,lift_speed=0.2,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true"
env = make_task("PandaGraspCube", {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02})
teacher = policies.TeacherPolicy(**policies.parse_teacher_spec(T))
moves, cmds = [], []
for seed in range(31337, 31357):
    rec = {"q": [], "a": []}
    class W:
        def reset(self, e): teacher.reset(e); self.e = e
        def __call__(self, obs):
            a = teacher(obs); rec["q"].append(self.e._mj_data.qpos[self.e._arm_qpos].copy()); rec["a"].append(a[:7].copy()); return a
    run_episode(env, W(), seed)
    q, a = np.array(rec["q"]), np.array(rec["a"])
    moves.append(np.abs(q.max(0) - q.min(0))); cmds.append(np.abs(a).max(0))
print("range of each joint over an episode (rad), mean of 20:", np.round(np.mean(moves, 0), 3))
print("largest |action| per joint (of max velocity 1 rad/s), mean of 20:", np.round(np.mean(cmds, 0), 2))
