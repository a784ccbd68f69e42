# PROBE (docs/measurements.md, "The one-shot policy beside the curriculum, off the paper's scene"): configs/
# recommended_one_shot.yaml (every penalty from the start, the curriculum's total budget) trained on the
# scene the curriculum's obstacle stage trains on instead of the paper's fixed one: every Table 1 object
# (the 6 cm cube in half the episodes) anywhere in +-11 cm, 2% joint noise, the two cylinders in 3 episodes
# of 4; its DAgger as the recommended base's (8 rounds of 100 episodes, the last 4 acting by the mean, 2
# workers); checkpoints selected as the obstacle stage's are (100 episodes of any object on R with the cylinders).
#   python -m rs_panda_grasp.curriculum docs/results/recommended/one_shot_randomised/config.yaml --runs-dir RUNS
run: recommended_one_shot_randomised
defaults:
  env_options:
    horizon: 600
    joint_noise: 0.02
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 300000
  eval_episodes: 30
  select: best
stages:
  - name: all_penalties
    env: PandaGraspAnyObjectObstacles
    timesteps: 1785600
    pretrain:
      rounds: 8
      episodes_per_round: 100
      mean_rounds: 4
      workers: 2
      teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
    env_options:
      object_xy_range: [0.11, 0.11]
      objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
      obstacle_probability: 0.75
      reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
    selection: {episodes: 100, env_options: {objects: [cube, small_cube, cylinder, screwdriver], object_xy_range: [0.08, 0.08], obstacle_probability: 1.0}}
