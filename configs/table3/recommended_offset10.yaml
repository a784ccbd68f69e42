# Table 3 from the recommended base policy: cube 10 cm further left (+y), fine-tuned for <= 250k env steps
# (the paper: 30-60 min of retraining: here 3 DAgger rounds of 60 episodes from the base, 111k env steps, then 134k
# PPO steps), evaluated with +-2 cm jitter around the displaced spot and 2% joint noise.
#   python -m rs_panda_grasp.curriculum configs/table3/recommended_offset10.yaml   (needs runs/recommended/base)
run: recommended_offset10
defaults:
  env_options:
    horizon: 600
    object_xy_range: [0.02, 0.02]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 60000
  eval_episodes: 30
  select: best
stages:
  - name: offset10
    env: PandaGraspCube
    start_from: runs/recommended/base
    # DAgger from the base first (training/pretrain.py, warm start): the PPO-only fine-tune of the previous
    # base (240k steps) took the moving cube from 68% to 62% and +20 cm from 51% to 97%; the teacher lifts
    # the moving cube 40/40 (seeds 424242+). Budget: 5 + 180 episodes of 600 steps + 134,400 PPO steps.
    pretrain: {rounds: 3, episodes_per_round: 60, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    timesteps: 120000
    env_options: {object_offset: [0.0, 0.10]}
