# Our practical schedule: the paper's curriculum (base, then redundancy, smoothing, obstacles,
# each warm-started from the one before, 0.5M steps each) with two measured changes that make
# the base task learnable in a 3M-step budget on 2 CPU cores:
#   * contacts on the finger pads (the task default, contact_geoms: pads), so that "both fingers
#     touch" needs the object between the fingers (whole fingers were exploited, open, in a probe);
#   * a dense lift term, lift_height: 2.0 = 2 x (fraction of the 0.1 m lift gained while grasped),
#     because the paper's reward pays nothing between grasping and the 0.1 m success height;
#   * a reverse curriculum, scripted_start: 0.5: half the training episodes start where the
#     scripted grasp has brought the scene after 0-400 steps (evaluation always starts at q0).
#     Without it, 3.4M steps of this config (and 1.2M of practical_clip) never touched the cube
#     with both pads.
# Everything else (Table 4 hyperparameters, nets, 600-step episodes) is the paper's.
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_clip.yaml   (output: runs/practical_clip/)
# Same as practical.yaml but 8 envs and SB3 clipped Gaussian instead of the tanh squash.
run: practical_clip
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
    scripted_start: 0.5            # half the episodes start from a scripted-grasp state
  n_envs: 8
  policy: {squash: false}        # SB3 clipped Gaussian (the learnability probe that grasped)
  checkpoint_every: 250000
  eval_episodes: 10
stages:
  - name: base
    timesteps: 3000000
  - name: redundancy
    start_from: base
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
