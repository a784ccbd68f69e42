# Table 3: fine-tune the base policy of full.yaml to a cube on a conveyor at 100 mm/s (paper: 60 min, 100%).
#
#   python -m rs_panda_grasp.curriculum configs/adapt_moving.yaml    (needs runs/full/base done)
#
# start_from is a checkpoint path (relative to the current folder): the base stage's final/.
# Reward: the baseline. Hyperparameters: the built-in defaults (Table 4), as listed in full.yaml.
run: adapt_moving
stages:
  - name: moving
    env: PandaGraspMovingCube
    start_from: runs/full/base
    timesteps: 1000000
    env_options: {conveyor_speed: 0.1}
