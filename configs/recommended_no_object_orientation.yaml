# Is the object's orientation in the state what the policy mis-reads on objects it never met? configs/recommended.yaml's
# base stage with the task option observe_object_orientation: false (the state's object quaternion reads the object
# upright at every step; the 46-dim layout stays, so the shipped tools, export included, take these policies as they
# are), everything else the same.
#   python -m rs_panda_grasp.curriculum configs/recommended_no_object_orientation.yaml [--seed 1]
# output: runs/recommended_no_object_orientation/{base,without_screwdriver}/ (results: docs/generalisation.md "Objects the policy never met")
# Why: the bases trained without the screwdriver (configs/recommended_leave_one_out.yaml) grasp it and then bend the
# wrist instead of lifting; fed their state with the object quaternion held at its value at reset
# (docs/results/leave_one_out/quat_probe.py), the same policies lift the misses too. Stages (independent, each from scratch):
#   base                 all four Table 1 objects, as the shipped base: what the orientation costs on Table 1 and on the
#                        novel objects (PandaGraspNovelObject: the ball rolls, the tall cylinder tips).
#   without_screwdriver  the leave-one-out stage without the screwdriver: does the held-out cost go?
run: recommended_no_object_orientation
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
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
  - name: without_screwdriver
    env_options: {objects: [cube, small_cube, cylinder]}
