# configs/recommended_no_object_orientation.yaml's base (recommended.yaml's, blind to the object's orientation) with
# the 6 cm cube drawn twice as often, as the blind-primitives recipe draws it, but without its three primitive shapes.
# Which part steadies the blind-primitives recipe (six of seven runs meet every base target)? Blindness alone meets
# them in four of six runs, the cube drawn twice reading the orientation in one of four (docs/measurements.md).
#   python -m rs_panda_grasp.curriculum docs/results/blind_cube2/config.yaml --seed K --runs-dir RUNS
run: recommended_blind_cube2
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
    objects: [cube, cube, small_cube, cylinder, screwdriver]
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  timesteps: 300000
  pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
stages:
  - name: base
