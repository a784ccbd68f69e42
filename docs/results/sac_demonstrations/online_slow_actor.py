"""Record of docs/measurements.md "SAC from demonstrations": run from the repository root after
`python -m rs_panda_grasp.curriculum docs/results/sac_demonstrations/config.yaml --runs-dir /tmp/sac_runs`
has written its step_0 (the clone, with its replay buffer)."""
import sys, numpy as np, time
from rs_panda_grasp.training.config import load_config
from rs_panda_grasp.training.envs import make_vec_env
from rs_panda_grasp.training.models import resume_model
from rs_panda_grasp.training.checkpoints import resolve_checkpoint
from pathlib import Path
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.callbacks import BaseCallback
cfg = load_config('docs/results/sac_demonstrations/config.yaml'); stage = cfg.stages[0]
venv = make_vec_env(stage)
model, vecnorm = resume_model(stage, venv, resolve_checkpoint(Path('/tmp/sac_runs/sac_recommended/base/checkpoints/step_0')))
lr=float(sys.argv[1]); model.lr_schedule=lambda _: lr; model.initial_qf_learning_rate=3e-4
model.policy_delay = int(sys.argv[2])
import jax.numpy as jnp
if len(sys.argv) > 4:  # ALPHA: the entropy coefficient set (it stays learned, from there)
    model.ent_coef_state = model.ent_coef_state.replace(params={'log_ent_coef': jnp.asarray(np.log(float(sys.argv[4])), dtype=jnp.float32)})
print('ent', model.ent_coef_state.params)
class CB(BaseCallback):
    def __init__(s): super().__init__(); s.eps=[]; s.t0=time.time()
    def _on_step(s):
        for info in s.locals['infos']:
            st=info.get('episode_stats')
            if st: s.eps.append(st['success']); 
        if len(s.eps) and len(s.eps) % 8 == 0 and s.locals['infos'] and any(i.get('episode_stats') for i in s.locals['infos']):
            print(s.num_timesteps, 'last 8 eps success', np.mean(s.eps[-8:]), 'all', round(np.mean(s.eps),2), round(time.time()-s.t0), flush=True)
        return True
model.set_logger(Logger(None, []))
model.learn(int(sys.argv[3]), callback=CB(), reset_num_timesteps=False)
