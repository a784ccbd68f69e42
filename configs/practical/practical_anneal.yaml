# Our practical schedule, the one we recommend: the paper's curriculum (base, then redundancy,
# smoothing, obstacles, each warm-started from the one before, 0.5M steps each) with three
# measured changes that make the base task learnable in a 3M-step base stage on 2 CPU cores:
#   * contacts on the finger pads (the task default, contact_geoms: pads), so that "both fingers
#     touch" needs the object between the fingers (whole fingers were exploited, open, in a probe);
#   * a dense lift term, lift_height: 2.0 = 2 x (fraction of the 0.1 m lift gained while grasped),
#     because the paper's reward pays nothing between grasping and the 0.1 m success height;
#   * a reverse curriculum: the base stage starts 80% of its training episodes where the scripted
#     grasp has brought the scene after 0-400 steps, and anneals that probability linearly to 0
#     by its last step, so that it ends on the distribution it is evaluated on (q0). Evaluation
#     always starts at q0. Fine-tuning stages start every episode at q0.
# Without warm starts, 3.4M steps never touched the cube with both pads; with a constant 0.5
# (practical_constant.yaml) the policy succeeded from warm starts but not from q0. Measured
# results: README, "Learnability". Everything else (Table 4 hyperparameters, nets, 600-step
# episodes, the authors' tanh(10 d) reach term) is the paper's.
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_anneal.yaml   (output: runs/practical_anneal/)
run: practical_anneal
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
  select: best                     # final/ = the best-evaluated checkpoint (PPO swings between them)
stages:
  - name: base
    timesteps: 3000000
    env_options: {scripted_start: 0.8}
    scripted_start_final: 0.0
  - name: redundancy
    start_from: base
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    checkpoint_every: 100000
    env_options: {scripted_start: 0.5, reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
    scripted_start_final: 0.0       # warm starts between the cylinders, annealed away
    policy: {mean_bound: 3.0}
    ppo: {learning_rate: 1.0e-4}
