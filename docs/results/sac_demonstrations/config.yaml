# SAC from demonstrations on the robust base task (an experiment, not a recipe: SAC undid the clone).
# configs/recommended.yaml's base stage (every Table 1 object, anywhere in +-11 cm, 2% joint noise, the
# same teacher and DAgger rounds) with SAC (SBX backend) in place of PPO: the replay buffer keeps every
# DAgger transition, and the critics are fit to them with the actor held before SAC trains
# (training/pretrain_sac.py).
#   python -m rs_panda_grasp.curriculum docs/results/sac_demonstrations/config.yaml --runs-dir /tmp/sac_runs
# Measured (docs/measurements.md "SAC from demonstrations"): the clone (step_0) lifts as PPO's does; SAC's
# first updates undo it (no training episode lifted in the first 28,800 steps), and so do updates at
# 1/30 of the learning rate. The run was stopped there.
# Departures from Table 4's SAC, and why:
#   pi, qf 256-256   the clone needs PPO's 256-256 actor to hold the teacher (recommended.yaml); the
#                    critics as wide
#   buffer 1M        holds the 480,000 demonstrated transitions and 300,000 of SAC's own (Table 4: 1e5)
#   learning_starts 0   the buffer is full of demonstrations before SAC's first step
#   one update per 4 env steps (train_freq 1, gradient_steps 1, 4 envs): 4x Table 4's rate of steps
#                    per second here (README, Speed); the clone already grasps
#   ent_coef auto_0.1   the entropy coefficient starts at 0.1, not 1.0: at 1.0 the entropy bonus is of
#                    the size of the task reward
run: sac_recommended
defaults:
  algo: sac
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 4
  policy: {pi: [256, 256], qf: [256, 256], activation: relu}
  sac:
    backend: sbx
    learning_rate: 3.0e-4
    buffer_size: 1000000
    learning_starts: 0
    batch_size: 512
    train_freq: 1
    gradient_steps: 1
    ent_coef: auto_0.1
    target_entropy: -8.0
  normalize: {update: false}
  checkpoint_every: 50000
  eval_episodes: 30
  select: best
  selection: {episodes: 100, env_options: {object_xy_range: [0.08, 0.08]}}
stages:
  - name: base
    timesteps: 300000
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, critic_updates: 20000, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
