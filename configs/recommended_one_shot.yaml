# One-shot against the recommended curriculum (issue 8, paper Section 5.3): every penalty from the
# start, in the obstacle scene, with the curriculum's total budget: the same DAgger clone of the
# scripted grasp (8 x 100 episodes, teacher limit_push 2.0) and then 1.2M PPO steps, the sum of the
# curriculum's base (300k) and its three fine-tuning stages (300k each). Hyperparameters as
# configs/recommended.yaml (see its header for each departure from Table 4); the clone's
# observation statistics are frozen and GAE lambda is 0.99, as in its fine-tuning stages.
#   python -m rs_panda_grasp.curriculum configs/recommended_one_shot.yaml   (output: runs/recommended_one_shot/)
run: recommended_one_shot
defaults:
  env_options:
    horizon: 600
    joint_noise: 0.02
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: all_penalties
    env: PandaGraspObstacles
    timesteps: 1200000
    pretrain: {rounds: 8, episodes_per_round: 100, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    env_options: {object_xy_range: [0.0, 0.0], reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 0.5, collision: 5.0}}
