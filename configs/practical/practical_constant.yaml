# Ablation of practical_anneal.yaml: the reverse curriculum held at a constant 0.5 (half the
# training episodes warm-started from a scripted-grasp state after 0-400 scripted steps) instead
# of annealed to 0. Measured: by 1.0M and 1.27M steps 31% of training episodes succeeded (nearly
# all warm-started ones), but the deterministic policy started at q0 moved 6 cm towards the cube
# and then ~1 m away from it, 0/2 successes (see README, "Learnability").
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_constant.yaml   (output: runs/practical_constant/)
run: practical_constant
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
    scripted_start: 0.5            # half the episodes start from a scripted-grasp state
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
  select: best                     # final/ = the best-evaluated checkpoint (PPO swings between them)
stages:
  - name: base
    timesteps: 3000000
  - name: redundancy
    start_from: base
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
