# configs/recommended.yaml's base stage with the 6 cm cube listed twice in `objects` (the draw is uniform over the
# list, so the cube gets 2/5 of the episodes instead of 1/4, each other Table 1 object 1/5): is the base recipe's
# run-to-run miss on the cube (five of eight runs met every base target, README) a matter of the cube's share?
#   python -m rs_panda_grasp.curriculum docs/results/cube_share/config.yaml --seed K --runs-dir RUNS
# Everything else is recommended.yaml's base, key for key.
run: recommended_cube_share
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    objects: [cube, cube, small_cube, cylinder, screwdriver]
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 300000
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
