# configs/recommended.yaml's base stage with a teacher that starts closing within 1.5 cm of its grasp point instead of
# 2 cm (close_radius 0.015). The weaker base runs miss the nominal cube with noise by lifting from a grasp near its top
# edge (docs/measurements.md, "How the weaker runs miss the nominal cube with noise"): at a 2 cm rise the grip site is
# 2.5-2.7 cm from the cube's centre in those misses, 1.7-2.0 cm in the lifts. The shipped teacher lands at 1.72 cm,
# this one at 1.34 cm (docs/results/revisit_failures/close_height.py, 200 episodes). Does the student land lower too?
#   python -m rs_panda_grasp.curriculum docs/results/close_radius/config.yaml --seed K --runs-dir RUNS
# Everything else is recommended.yaml's base, key for key.
run: recommended_close_radius
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 300000
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0, close_radius: 0.015}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
