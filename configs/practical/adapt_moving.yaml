# Table 3 with practical_anneal.yaml's base policy: fine-tune it on the changed task (1M steps;
# the paper retrained 30 min for the offsets and 60 min for the moving cube).
#   python -m rs_panda_grasp.curriculum configs/practical/adapt_moving.yaml   (needs runs/practical_anneal/base)
run: practical_anneal_adapt_moving
defaults:
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}
    scripted_start: 0.5            # warm starts on the new task, annealed to 0 over the stage
  n_envs: 16
  scripted_start_final: 0.0
  checkpoint_every: 100000
  eval_episodes: 10
  select: best
  policy: {mean_bound: 3.0}      # bounded pre-tanh mean: unbounded, 3 of 3 runs went NaN (train.py)
stages:
  - name: moving
    env: PandaGraspMovingCube
    start_from: runs/practical_anneal/base
    timesteps: 1000000
    env_options: {conveyor_speed: 0.1}
