# One-shot against the recommended curriculum (issue 8, paper Section 5.3): every penalty from the
# start, in the obstacle scene, with the curriculum's total budget of env steps: a DAgger clone of the
# scripted grasp (8 x 100 episodes, 480k steps, as the base's) and then 1,785,600 PPO steps, so that the
# total, 2,265,600, matches the curriculum's 2,265,000: base 480,000 + 307,200, three fine-tuning
# stages of 3,000 + 240,000 + 249,600 each (PPO runs in whole 19,200-step rollouts). The teacher is the curriculum's last (the smoothing and obstacle
# stages' smoothest teacher that lifts), so the one-shot run starts from the best demonstrations the
# curriculum has. Hyperparameters as configs/recommended.yaml (see its header for each departure from
# Table 4); the clone's observation statistics are frozen and GAE lambda is 0.99, as in its
# fine-tuning stages. Checkpoints every 300k steps (selection scores each one).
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
  checkpoint_every: 300000
  eval_episodes: 30
  select: best
stages:
  - name: all_penalties
    env: PandaGraspObstacles
    timesteps: 1785600
    pretrain:
      rounds: 8
      episodes_per_round: 100
      teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
    env_options: {object_xy_range: [0.0, 0.0], reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 0.5, collision: 5.0}}
