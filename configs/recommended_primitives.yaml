# Does a wider training set help the base grasp objects it never met? configs/recommended.yaml's base stage
# trained on the four Table 1 objects plus three primitive shapes (PandaGraspPrimitives, tasks/primitives.py:
# a 7 cm tall box, a 3 cm thin cylinder, a 9 cm bar lying along x), one drawn per episode, on the same budget
# and recipe (DAgger 8 rounds of 100 episodes, PPO 300k steps), so each Table 1 object gets 4/7 of the
# shipped base's share of the data.
#   python -m rs_panda_grasp.curriculum configs/recommended_primitives.yaml [--seed 1]
# output: runs/recommended_primitives/{base,without_screwdriver}/ (results: docs/generalisation.md "Objects the policy never met")
# Stages (independent, each from scratch):
#   base                 all seven: the Table 1 objects on R (do they pay for the primitives?) and the five
#                        novel objects of PandaGraspNovelObject, none of which is a primitive here.
#   without_screwdriver  all but the screwdriver, the held-out object that cost the leave-one-out bases most
#                        (configs/recommended_leave_one_out.yaml: 149 / 126 of 200 against the shipped 200):
#                        do more shapes stand in for the one left out?
# The scripted teacher (the DAgger labels) lifts each primitive 30/30 on R (seeds 777+, README).
run: recommended_primitives
defaults:
  env: PandaGraspPrimitives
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
  pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
stages:
  - name: base
  - name: without_screwdriver
    env_options: {objects: [cube, small_cube, cylinder, tall_box, thin_cylinder, bar]}
