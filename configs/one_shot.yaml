# Section 5.3: all three penalties from scratch for 11.5M steps, in the obstacle scene (paper: fails to lift).
#
#   python -m rs_panda_grasp.curriculum configs/one_shot.yaml  (output: runs/one_shot/all_penalties/)
#
# Hyperparameters: the built-in defaults (Table 4), as listed in full.yaml.
run: one_shot
stages:
  - name: all_penalties
    env: PandaGraspObstacles
    timesteps: 11500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
