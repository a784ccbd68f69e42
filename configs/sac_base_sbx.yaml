# Section 6's SAC run (configs/sac_base.yaml) on the SBX backend: the same algorithm and
# hyperparameters, with SAC's update in JAX (sbx-rl, the `sbx` extra that setup.sh installs).
#
#   python -m rs_panda_grasp.curriculum configs/sac_base_sbx.yaml  (output: runs/sac_base_sbx/base/)
#
# bench_train on this 2-core machine: 1.6x (median of three runs) to 2.9x SB3 SAC's training steps/s at this ratio (one
# 512-sample update of actor and twin 128-128 critics per env step). Checkpoints resume, evaluate
# and export as SB3 ones do (rs_panda_grasp/training/sac_sbx.py).
run: sac_base_sbx
defaults:
  algo: sac
  n_envs: 4
  policy:
    pi: [64, 64]
    qf: [128, 128]
    activation: relu
  sac:
    backend: sbx                 # sb3 (default) | sbx
    learning_rate: 3.0e-4
    buffer_size: 100000          # Table 4: replay buffer 1e5
    learning_starts: 10000
    batch_size: 512
    tau: 0.005
    gamma: 0.99
    train_freq: 1
    gradient_steps: -1           # one update per env step collected (across envs)
    ent_coef: auto
    target_entropy: -8.0         # -dim(A)
    target_update_interval: 1    # SBX updates the targets every gradient step (must stay 1)
  checkpoint_every: 100000
  # final/ = the best-scored checkpoint, as in the PPO runs: SAC's deterministic policy lifts at some
  # checkpoints and not at others (README, Speed). Scored on 100 episodes of the cube within +-2 cm
  # of its spot, so that the episodes differ (on the fixed cube every one is the same episode).
  select: best
  selection: {episodes: 100, env_options: {object_xy_range: [0.02, 0.02]}}
stages:
  - name: base
    timesteps: 2000000
