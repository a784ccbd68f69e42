# configs/recommended.yaml's base stage with DAgger revisiting the starts it failed on (pretrain.revisit_failures:
# each round the policy acts, up to 30 more episodes from the starts of earlier episodes that did not lift, the latest
# first, until one lifts). The recipe met every base target in five of eight runs, each miss on the 6 cm cube, whose
# misses are a few percent of starts where the deterministic policy stalls (docs/measurements.md, "how seed 2's misses
# end"): are those starts' states labelled too rarely?
#   python -m rs_panda_grasp.curriculum docs/results/revisit_failures/config.yaml --seed K --runs-dir RUNS
# Everything else is recommended.yaml's base, key for key; the fresh episodes' seeds are the shipped recipe's.
run: recommended_revisit_failures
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
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, revisit_failures: 30, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
