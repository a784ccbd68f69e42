# A second training seed of the recommended obstacle stage (DAgger on the obstacle scene, then PPO), from the
# same smoothing stage as runs/recommended/obstacles (training seed 0): the model, its training envs and its
# DAgger episodes use seed 1. Everything else is configs/recommended.yaml's obstacle stage.
#   python -m rs_panda_grasp.curriculum configs/recommended_obstacles_seed1.yaml   (needs runs/recommended/smoothing)
run: recommended_obstacles_seed1
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy:
    pi: [256, 256]
    vf: [256, 256]
    log_std_init: -1.5
    squash: env
  ppo: {learning_rate: 0.0001, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
- name: obstacles
  start_from: runs/recommended/smoothing
  env: PandaGraspObstacles
  pretrain:
    rounds: 4
    episodes_per_round: 100
    teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
  timesteps: 240000
  env_options:
    object_xy_range: [0.0, 0.0]
    reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
  ppo: {gae_lambda: 0.99}
  normalize: {update: false}
  seed: 1
