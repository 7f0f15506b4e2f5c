"""One SAC update (SB3's order) in PyTorch eager, at the sizes of mdpo's bench_update:
obs 17, action 6, two hidden layers of 256, batch 256, float32, Adam 3e-4, tau 0.005.
The critics' gradients are off during the actor loss (their fastest honest form).

With a third argument bf16, every forward pass and loss runs under
torch.autocast("cpu", dtype=torch.bfloat16): PyTorch's own mixed precision, whose products take
bf16 inputs (oneDNN's kernels on a CPU with AVX-512 BF16 or AMX) while weights and Adam stay fp32.

usage: python3 sac_pytorch.py THREADS ITERATIONS [fp32|bf16]   -> prints "ms_per_update=<x>"
"""
import math
import os
import sys
import time

import torch
from torch import nn

# Other sizes for bench/scaling: SIZES=obs,action,hidden,batch in the environment.
OBS, ACT, HIDDEN, BATCH = (int(x) for x in os.environ.get("SIZES", "17,6,256,256").split(","))
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def mlp(sizes, relu_last=False):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes) or relu_last:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Actor(nn.Module):
    def __init__(self):
        super().__init__()
        self.trunk = mlp([OBS, HIDDEN, HIDDEN], relu_last=True)
        self.mu = nn.Linear(HIDDEN, ACT)
        self.log_std = nn.Linear(HIDDEN, ACT)

    def sample(self, obs):
        h = self.trunk(obs)
        mu, log_std = self.mu(h), self.log_std(h).clamp(LOG_STD_MIN, LOG_STD_MAX)
        eps = torch.randn_like(mu)
        u = mu + log_std.exp() * eps
        # log N(u; mu, sigma) - log(1 - tanh(u)^2), the squash term in its stable form
        logp = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(1, keepdim=True)
        logp = logp - (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(1, keepdim=True)
        return torch.tanh(u), logp


def main():
    threads, iterations = int(sys.argv[1]), int(sys.argv[2])
    bf16 = len(sys.argv) > 3 and sys.argv[3] == "bf16"

    def autocast():
        return torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16)

    torch.set_num_threads(threads)
    torch.manual_seed(0)
    actor = Actor()
    q1, q2 = mlp([OBS + ACT, HIDDEN, HIDDEN, 1]), mlp([OBS + ACT, HIDDEN, HIDDEN, 1])
    q1_t, q2_t = mlp([OBS + ACT, HIDDEN, HIDDEN, 1]), mlp([OBS + ACT, HIDDEN, HIDDEN, 1])
    q1_t.load_state_dict(q1.state_dict())
    q2_t.load_state_dict(q2.state_dict())
    critic_params = list(q1.parameters()) + list(q2.parameters())
    target_params = list(q1_t.parameters()) + list(q2_t.parameters())
    log_alpha = torch.zeros(1, requires_grad=True)
    actor_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    critic_opt = torch.optim.Adam(critic_params, lr=3e-4)
    alpha_opt = torch.optim.Adam([log_alpha], lr=3e-4)
    target_entropy = -float(ACT)

    n = 100_000  # a filled replay buffer, sampled uniformly
    buf_obs, buf_next = torch.randn(n, OBS), torch.randn(n, OBS)
    buf_act, buf_rew = torch.rand(n, ACT) * 2 - 1, torch.randn(n, 1)
    buf_done = (torch.rand(n, 1) < 0.002).float()

    def update():
        idx = torch.randint(0, n, (BATCH,))
        obs, act, rew, nxt, done = buf_obs[idx], buf_act[idx], buf_rew[idx], buf_next[idx], buf_done[idx]
        with autocast():
            a_pi, logp = actor.sample(obs)
        alpha_loss = -(log_alpha * (logp.detach() + target_entropy)).mean()
        alpha_opt.zero_grad()
        alpha_loss.backward()
        alpha_opt.step()
        alpha = log_alpha.detach().exp()
        with torch.no_grad(), autocast():
            a_next, logp_next = actor.sample(nxt)
            sa_next = torch.cat([nxt, a_next], 1)
            q_next = torch.min(q1_t(sa_next), q2_t(sa_next)) - alpha * logp_next
            y = rew + 0.99 * (1 - done) * q_next
        with autocast():
            sa = torch.cat([obs, act], 1)
            critic_loss = 0.5 * (nn.functional.mse_loss(q1(sa), y) + nn.functional.mse_loss(q2(sa), y))
        critic_opt.zero_grad()
        critic_loss.backward()
        critic_opt.step()
        for p in critic_params:
            p.requires_grad_(False)
        with autocast():
            sa_pi = torch.cat([obs, a_pi], 1)
            actor_loss = (alpha * logp - torch.min(q1(sa_pi), q2(sa_pi))).mean()
        actor_opt.zero_grad()
        actor_loss.backward()
        actor_opt.step()
        for p in critic_params:
            p.requires_grad_(True)
        with torch.no_grad():
            torch._foreach_mul_(target_params, 0.995)
            torch._foreach_add_(target_params, critic_params, alpha=0.005)

    for _ in range(20):  # warm-up
        update()
    start = time.perf_counter()
    for _ in range(iterations):
        update()
    ms = (time.perf_counter() - start) / iterations * 1e3
    print("loaded: " + loaded_libraries(), file=sys.stderr)
    if bf16:
        with autocast():
            dtype = q1(torch.randn(BATCH, OBS + ACT)).dtype
        print(f"autocast: the critic's output is {dtype}", file=sys.stderr)
    print(f"ms_per_update={ms:.3f}")


def loaded_libraries():
    """The BLAS, OpenMP and allocator libraries this process mapped: which ones ran."""
    keys = ("blas", "lapack", "omp", "jemalloc", "dnnl", "mkl")
    with open("/proc/self/maps") as f:
        paths = {line.split()[-1] for line in f if "/" in line}
    return " ".join(sorted(p for p in paths if any(k in os.path.basename(p) for k in keys)))


if __name__ == "__main__":
    main()
