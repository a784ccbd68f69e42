# Every stage of full.yaml at a few thousand steps: the whole pipeline in a couple of minutes (a smoke test).
#
#   python -m rs_panda_grasp.curriculum configs/smoke.yaml     (output: runs/smoke/<stage>/)
#
# Same envs, rewards and hyperparameters as full.yaml (the built-in defaults); only the
# timesteps, checkpoint interval and evaluation length are cut, and 4 envs instead of 16 so that
# episodes (600 steps each) end within a few thousand steps and every stage writes curve rows.
# It learns nothing useful.
run: smoke
defaults:
  env_options: {horizon: 600}
  n_envs: 4                      # rollout: 4 x 450 = 1,800 steps
  checkpoint_every: 3600
  eval_episodes: 2
stages:
  - name: base
    timesteps: 7200
  - name: redundancy
    start_from: base
    timesteps: 3600
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 3600
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 3600
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
