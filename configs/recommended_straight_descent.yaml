# Does the teacher's descent funnel teach the base to hesitate over tall objects it never met?
# configs/recommended.yaml's base stage with the teacher descending straight (descend_funnel 0, the
# ScriptedGrasp default) and everything else the same, training seed 0.
#   python -m rs_panda_grasp.curriculum configs/recommended_straight_descent.yaml
# output: runs/recommended_straight_descent/base/ (results: docs/generalisation.md "Objects the policy never met")
# Why: the shipped bases lift the novel 8 cm tall cylinder (PandaGraspNovelObject) 15-18 of 37 on R, their
# hand hovering over its top; the base trained without the 6 cm cube (configs/recommended_leave_one_out.yaml),
# the only training object the funnel acts on (objects >= 5 cm tall), lifted it 37/37. This run removes
# the funnel and keeps the 6 cm cube. Before the funnel (2026-12-15) bases of this recipe lifted the
# nominal cube with 2% noise 95% / 94% (seeds 0 / 1; with the funnel 99.5% / 98%): the funnel's cost on
# the cube is known, its effect on the novel objects is the question.
run: recommended_straight_descent
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  timesteps: 300000
stages:
  - name: base
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 0.0}}
