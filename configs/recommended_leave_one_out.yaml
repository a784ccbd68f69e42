# Which Table 1 object can the robust base grasp without ever having met it? configs/recommended.yaml's base
# stage four times, each trained on three of the four objects (task option objects) and evaluated on the
# fourth, training seed 0. The paper's Table 1 trains on the cube alone and tests the others; the recommended
# base trains on all four, so its Table 1 rows are objects it was trained on. These runs measure the
# generalisation to an object outside the training set, on the same budget and recipe.
#   python -m rs_panda_grasp.curriculum configs/recommended_leave_one_out.yaml
# output: runs/recommended_leave_one_out/<stage>/ (results: docs/generalisation.md "Objects the policy never met")
# Everything is the recommended base's: DAgger 8 rounds of 100 episodes (4 acting by the mean, 2 workers),
# the teacher limit_push 2.0 and descend_funnel 4.0, 300k PPO steps, selection on 30 episodes of the
# stage's own env (the three objects: the held-out one never takes part in training or selection).
run: recommended_leave_one_out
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
  pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
stages:
  - name: without_cube
    env_options: {objects: [small_cube, cylinder, screwdriver]}
  - name: without_screwdriver
    env_options: {objects: [cube, small_cube, cylinder]}
  - name: without_cylinder
    env_options: {objects: [cube, small_cube, screwdriver]}
  - name: without_small_cube
    env_options: {objects: [cube, cylinder, screwdriver]}
