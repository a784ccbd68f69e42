# The recommended obstacle stage trained for an unknown grasp friction: configs/recommended.yaml's obstacle
# stage (DAgger with its teacher, then PPO, on any object over R's positions with the paper's two cylinders
# in 3 episodes of 4; the same weights, budget and selection) plus grasp_friction_range [0.1, 1.0], from each
# seed's friction-trained smoothing stage (runs/recommended_friction/), training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum configs/recommended_friction_obstacles.yaml   (needs
#   runs/recommended_friction/smoothing, smoothing_seed1; output, shipped: runs/recommended_friction_obstacles/)
# Why: the chain's shipped obstacle stages lift 155 / 157 of 200 on R at a tenth of the grasp friction.
# Measured, 200 episodes (seeds 424242-424441), seeds 0 / 1 (docs/results/friction_obstacles/, docs/real_cell.md
# "Training for the friction"): the paper's scene 200 / 199 with no collision; any object on R 200 / 198;
# R with the cylinders 200 / 198, collisions in 9 / 3 episodes (shipped 3 / 6); R at a tenth of the
# friction 167 / 173 (shipped 155 / 157).
run: recommended_friction_obstacles
defaults:
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    grasp_friction_range: [0.1, 1.0]
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  env: PandaGraspAnyObjectObstacles
  pretrain:
    rounds: 4
    episodes_per_round: 100
    teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
  timesteps: 240000
  selection: {episodes: 100, env_options: {objects: [cube, small_cube, cylinder, screwdriver], object_xy_range: [0.08, 0.08], obstacle_probability: 1.0}}
stages:
  - name: obstacles
    start_from: runs/recommended_friction/smoothing
    env_options:
      objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
      obstacle_probability: 0.75
      reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
  - name: obstacles_seed1
    start_from: runs/recommended_friction/smoothing_seed1
    seed: 1
    env_options:
      objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
      obstacle_probability: 0.75
      reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
