"""Floor of one SAC update at configs/sac_base.yaml's sizes in plain torch (no SB3): twin critics
128-128 with target copies, actor 64-64 (Gaussian, tanh), batch 512, fused Adam; entropy fixed."""
import copy, time, torch, torch.nn as nn
torch.set_num_threads(1)
B, OBS, ACT = 512, 46, 8
def mlp(i, o, h): return nn.Sequential(nn.Linear(i, h[0]), nn.ReLU(), nn.Linear(h[0], h[1]), nn.ReLU(), nn.Linear(h[1], o))
actor = mlp(OBS, 2 * ACT, (64, 64)); q1 = mlp(OBS + ACT, 1, (128, 128)); q2 = mlp(OBS + ACT, 1, (128, 128))
t1, t2 = copy.deepcopy(q1), copy.deepcopy(q2)
opt_q = torch.optim.Adam(list(q1.parameters()) + list(q2.parameters()), lr=3e-4, fused=True)
opt_a = torch.optim.Adam(actor.parameters(), lr=3e-4, fused=True)
obs, nxt = torch.randn(B, OBS), torch.randn(B, OBS); act = torch.rand(B, ACT) * 2 - 1; rew, done = torch.randn(B, 1), torch.zeros(B, 1)
alpha = 0.1
def sample(o):
    mu, log_std = actor(o).chunk(2, -1); std = log_std.clamp(-20, 2).exp()
    u = mu + std * torch.randn_like(mu); a = torch.tanh(u)
    lp = (-0.5 * ((u - mu) / std) ** 2 - std.log()).sum(-1, keepdim=True) - torch.log(1 - a ** 2 + 1e-6).sum(-1, keepdim=True)
    return a, lp
def update():
    with torch.no_grad():
        a2, lp2 = sample(nxt); x2 = torch.cat([nxt, a2], -1)
        y = rew + 0.99 * (1 - done) * (torch.min(t1(x2), t2(x2)) - alpha * lp2)
    x = torch.cat([obs, act], -1)
    lq = ((q1(x) - y) ** 2).mean() + ((q2(x) - y) ** 2).mean()
    opt_q.zero_grad(set_to_none=True); lq.backward(); opt_q.step()
    a, lp = sample(obs); xa = torch.cat([obs, a], -1)
    la = (alpha * lp - torch.min(q1(xa), q2(xa))).mean()
    opt_a.zero_grad(set_to_none=True); la.backward(); opt_a.step()
    with torch.no_grad():
        for net, tgt in ((q1, t1), (q2, t2)):
            torch._foreach_lerp_(list(tgt.parameters()), list(net.parameters()), 0.005)
for _ in range(100): update()
best = 1e9
for r in range(5):
    t = time.perf_counter()
    for _ in range(300): update()
    best = min(best, (time.perf_counter() - t) / 300)
print(f"plain-torch SAC update, 1 thread: {best*1e3:.2f} ms")
