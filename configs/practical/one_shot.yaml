# One-shot comparison for practical.yaml (paper Section 5.3): every penalty from scratch on the
# obstacle scene, for the curriculum's whole budget (3M + 3 x 0.5M = 4.5M steps).
run: practical_one_shot
defaults:
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}
    scripted_start: 0.5
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
stages:
  - name: all_penalties
    env: PandaGraspObstacles
    timesteps: 4500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
