# Table 3: fine-tune the base policy of full.yaml to the cube moved +20 cm (paper: 30 min, 100%).
#
#   python -m rs_panda_grasp.curriculum configs/adapt_offset20.yaml   (needs runs/full/base done)
#
# start_from is a checkpoint path (relative to the current folder): the base stage's final/.
# Reward: the baseline. Hyperparameters: the built-in defaults (Table 4), as listed in full.yaml.
run: adapt_offset20
stages:
  - name: offset20
    start_from: runs/full/base
    timesteps: 500000
    env_options: {object_offset: [0.0, 0.20]}
