# One-shot comparison for practical_anneal.yaml (paper Section 5.3): every penalty from scratch on
# the obstacle scene, for the curriculum's whole budget (3M + 3 x 0.5M = 4.5M steps), with the
# same annealed reverse curriculum (warm starts 0.8 -> 0 over the stage).
#
#   python -m rs_panda_grasp.curriculum configs/practical/one_shot.yaml   (output: runs/practical_anneal_one_shot/)
run: practical_anneal_one_shot
defaults:
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
  select: best
stages:
  - name: all_penalties
    env: PandaGraspObstacles
    timesteps: 4500000
    env_options: {scripted_start: 0.8, reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
    scripted_start_final: 0.0
