"""Floor of one PPO minibatch update at Table 4's sizes in plain torch (no SB3): policy 64-64 and
value 128-128 (tanh), batch 512, clipped surrogate + value loss, grad clip, Adam (fused with FUSED=1,
torch.compile of the update with COMPILE=1). Argument: torch threads."""
import os, time, torch, torch.nn as nn, sys
torch.set_num_threads(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
B, OBS, ACT = 512, 46, 8
pi = nn.Sequential(nn.Linear(OBS, 64), nn.Tanh(), nn.Linear(64, 64), nn.Tanh(), nn.Linear(64, ACT))
vf = nn.Sequential(nn.Linear(OBS, 128), nn.Tanh(), nn.Linear(128, 128), nn.Tanh(), nn.Linear(128, 1))
log_std = nn.Parameter(torch.zeros(ACT))
params = list(pi.parameters()) + list(vf.parameters()) + [log_std]
opt = torch.optim.Adam(params, lr=3e-4, eps=1e-5, fused=bool(os.environ.get('FUSED')))
obs = torch.randn(B, OBS); act = torch.randn(B, ACT); old_lp = torch.randn(B); adv = torch.randn(B); ret = torch.randn(B)
def update():
    mean = pi(obs)
    lp = (-0.5 * ((act - mean) / log_std.exp()) ** 2 - log_std).sum(-1)
    ratio = (lp - old_lp).exp()
    loss = -torch.min(ratio * adv, ratio.clamp(0.8, 1.2) * adv).mean() + 0.5 * ((vf(obs).squeeze(-1) - ret) ** 2).mean()
    opt.zero_grad(set_to_none=True); loss.backward(); nn.utils.clip_grad_norm_(params, 0.5); opt.step()
import os
if os.environ.get('COMPILE'):
    update = torch.compile(update)
for _ in range(200): update()
best = 1e9
for r in range(5):
    t = time.perf_counter()
    for _ in range(600): update()
    best = min(best, (time.perf_counter() - t) / 600)
macs = B * (OBS*64 + 64*64 + 64*ACT + OBS*128 + 128*128 + 128)
print(f"threads {torch.get_num_threads()}: {best*1e3:.3f} ms per minibatch update; 60 per rollout = {60*best:.3f} s; ~{3*2*macs/best/1e9:.1f} GFLOP/s (fwd+bwd ~3x fwd)")
# big matmul peak
a = torch.randn(2048, 2048); b = torch.randn(2048, 2048)
for _ in range(3): a @ b
t = time.perf_counter(); n = 10
for _ in range(n): a @ b
dt = (time.perf_counter() - t) / n
print(f"  2048^3 matmul: {2*2048**3/dt/1e9:.0f} GFLOP/s")
x = torch.randn(512, 128); w = torch.randn(128, 128)
for _ in range(100): x @ w
t = time.perf_counter()
for _ in range(5000): x @ w
dt = (time.perf_counter() - t) / 5000
print(f"  512x128x128 matmul: {dt*1e6:.1f} us, {2*512*128*128/dt/1e9:.1f} GFLOP/s")
