#!/usr/bin/python3
"""reference_a2c.py: a hand-written PyTorch-in-Python A2C on MPE's simple_reference.

It is the speed anchor that docs/performance.md's "A2C training" table compares infobot's C++
trainer against (its "reference" column): the same task, network, batch and update as
`build/infobot_bench_train particles/reference 2000`, written the way a Python researcher would
write it: 16 numpy environments stepped one after another in a Python loop, torch for the network.
It prints its throughput in infobot_bench_train's format, and every --log-every updates the mean
return and final distance of the last 100 episodes, so that a reader can see it learns.

Run it with Debian's interpreter, which has python3-torch and python3-numpy:
    /usr/bin/python3 bench/reference_a2c.py [--updates 2000] [--warmup 50] [--seed 0] [--log-every 500]
Only the --updates after the --warmup ones are timed. The run uses one torch thread and one
OpenBLAS thread (OPENBLAS_NUM_THREADS=1 unless set), as infobot's agents::PinThreads.

What it matches in infobot, on purpose:
  environment  particles/reference with its defaults (particles/reference.{h,cpp}, common.h), which is
               MPE's simple_reference: 2 agents and 3 landmarks with MPE's colours, positions uniform
               in [-1, 1]^2, no collisions, MPE's World.step (velocity * (1 - 0.25) + force / mass *
               dt with mass 1 and dt 0.1, no speed limit; force = 5 x the one-hot move, 0 none, 1 +x,
               2 -x, 3 +y, 4 -y), each agent's target landmark is one for the OTHER agent, the shared
               reward -sum_k |p_other(k) - p_target(k)|^2 (MPE's collaborative sum of the -dist^2),
               episodes truncated at 25 steps, then reset.
  layout       per agent D = 11 observation values (own velocity, the 3 landmarks relative to the
               agent, the colour of the other agent's target) and G = 10 goal values (the other
               agent's last utterance, one-hot: infobot's message_channel "goal"); one row per
               agent, instance-major, 16 x 2 = 32 rows per step, parameters shared by both agents.
  network      NetworkOptions' defaults (agents/options.h, policy.cpp, bottleneck.cpp): encoder on
               [h, g] Linear(D+G, 64) tanh Linear(64, 2*16) -> mu, logvar clamped to [-10, 4];
               z = mu + exp(logvar / 2) * eps; KL against N(0, I); actor on [h, z] 2 x (128, tanh);
               logits Linear(128, 5 + 10), two categoricals (move, say), weights scaled by 0.01 at
               initialisation; a local critic on [h, g] 3 x (128, tanh) then Linear(128, 1).
  update       A2COptions / CommonOptions (a2c.cpp, a2c_autograd.cpp): 5-step rollouts; the rollout
               keeps eps, so the update sees the rollout's z; n-step returns with gamma 0.99 on the
               reward r - beta * KL (beta 0.01), bootstrapped from V(next observation), and where the
               time limit ended an episode from V(final observation) of the ended episode; loss
               -mean(A.detach * log pi) + 0.5 mean(A^2) - 0.01 mean(H) + 0.01 mean(KL), with
               log pi and H summed over the two components; gradient norm clipped to 0.5; RMSprop
               lr 7e-4, alpha 0.99, eps 1e-5 (no momentum, not centred).
  timing       env-steps count instances (16 per step), as infobot_bench_train; "forward" is the
               rollout's inference, sampling, bootstrap values and returns, "backward+optimiser" the
               update's forward pass over the rollout, backward, clipping and the RMSprop step (what
               infobot's autograd backend does there; its kernel backend reuses the rollout's
               activations instead).
Not matched: the random streams (a seed gives another trajectory than infobot's); the
environment computes in float64 as MPE's numpy does (infobot's in float32), observations are cast
to float32 for the network; the parameters are separate tensors, not infobot's flat buffer; and
glibc's malloc keeps its defaults (infobot_bench_train raises its mmap / trim thresholds).
"""
import argparse
import collections
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy / torch load OpenBLAS

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

# particles/reference defaults (MPE's simple_reference).
N_AGENTS, N_LANDMARKS, VOCAB, N_MOVES, MAX_STEPS = 2, 3, 10, 5, 25
DT, DAMPING, ACCEL, MASS = 0.1, 0.25, 5.0, 1.0
COLOURS = np.array([[0.75, 0.25, 0.25], [0.25, 0.75, 0.25], [0.25, 0.25, 0.75]])
MOVES = np.array([[0.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])  # one-hot move -> u
D = 2 + 2 * N_LANDMARKS + 3  # observation per agent: 11
G = VOCAB                    # goal channel per agent: the other agent's utterance, 10
# The benchmark's batch and infobot's defaults.
N_ENVS, N_STEPS, ROWS = 16, 5, 16 * N_AGENTS
Z, ENC_HIDDEN, ACTOR_HIDDEN, CRITIC_HIDDEN = 16, 64, 128, 128
MIN_LOGVAR, MAX_LOGVAR = -10.0, 4.0
GAMMA, BETA, ENT_COEF, VALUE_COEF, MAX_GRAD_NORM = 0.99, 0.01, 0.01, 0.5, 0.5
LR, RMS_ALPHA, RMS_EPS = 7e-4, 0.99, 1e-5


class SimpleReference:
    """One simple_reference instance: bodies 0, 1 are the agents, 2..4 the landmarks."""

    def __init__(self, rng):
        self.rng = rng
        self.reset()

    def reset(self):
        self.target = self.rng.integers(0, N_LANDMARKS, size=N_AGENTS)  # agent k's goal_b, for agent 1 - k
        self.pos = self.rng.uniform(-1.0, 1.0, size=(N_AGENTS + N_LANDMARKS, 2))
        self.vel = np.zeros((N_AGENTS, 2))
        self.said = np.zeros((N_AGENTS, VOCAB))  # the communication state c, zero at the start
        self.t = 0

    def step(self, move, say):
        """move, say: [2] ints. Returns (shared reward, final distance, episode over)."""
        force = MOVES[move] * ACCEL
        self.vel = self.vel * (1.0 - DAMPING) + force / MASS * DT  # landmarks are not movable
        self.pos[:N_AGENTS] += self.vel * DT
        self.said = np.eye(VOCAB)[say]
        self.t += 1
        d2 = np.square(self.pos[[1, 0]] - self.pos[N_AGENTS + self.target]).sum(1)  # other agent to k's target
        return -d2.sum(), np.sqrt(d2).mean(), self.t >= MAX_STEPS

    def observe(self, obs, goal):
        """Writes obs [2, D] and goal [2, G]."""
        obs[:, 0:2] = self.vel
        obs[:, 2:8] = (self.pos[None, N_AGENTS:] - self.pos[:N_AGENTS, None]).reshape(N_AGENTS, -1)
        obs[:, 8:11] = COLOURS[self.target]
        goal[:] = self.said[[1, 0]]  # what the other agent said last


class VecEnv:
    """N instances stepped in a Python loop; same-step auto-reset, as infobot's VectorEnv."""

    def __init__(self, n, seed):
        self.envs = [SimpleReference(np.random.default_rng([seed, i])) for i in range(n)]
        self.obs, self.goal = np.zeros((n, N_AGENTS, D)), np.zeros((n, N_AGENTS, G))
        self.final_obs, self.final_goal = np.zeros_like(self.obs), np.zeros_like(self.goal)
        for i, e in enumerate(self.envs):
            e.observe(self.obs[i], self.goal[i])
        self.ep_return = np.zeros(n)
        self.returns = collections.deque(maxlen=100)    # infobot's episode_window
        self.distances = collections.deque(maxlen=100)  # final_distance

    def step(self, actions):
        """actions [n * 2, 2] (move, say). Returns reward [n] and done [n] (all time-limit ends)."""
        n = len(self.envs)
        reward, done = np.zeros(n), np.zeros(n, dtype=bool)
        for i, e in enumerate(self.envs):
            a = actions[N_AGENTS * i:N_AGENTS * (i + 1)]
            reward[i], dist, done[i] = e.step(a[:, 0], a[:, 1])
            self.ep_return[i] += reward[i]
            if done[i]:
                e.observe(self.final_obs[i], self.final_goal[i])
                self.returns.append(self.ep_return[i])
                self.distances.append(dist)
                self.ep_return[i] = 0.0
                e.reset()
            e.observe(self.obs[i], self.goal[i])
        return reward, done


def mlp(n_in, width, layers):
    mods = []
    for _ in range(layers):
        mods += [nn.Linear(n_in, width), nn.Tanh()]
        n_in = width
    return nn.Sequential(*mods)


class Policy(nn.Module):
    def __init__(self):
        super().__init__()
        self.encoder = nn.Sequential(nn.Linear(D + G, ENC_HIDDEN), nn.Tanh(), nn.Linear(ENC_HIDDEN, 2 * Z))
        self.actor = mlp(D + Z, ACTOR_HIDDEN, 2)
        self.critic = mlp(D + G, CRITIC_HIDDEN, 3)
        self.logits = nn.Linear(ACTOR_HIDDEN, N_MOVES + VOCAB)
        self.value_head = nn.Linear(CRITIC_HIDDEN, 1)
        with torch.no_grad():
            self.logits.weight.mul_(0.01)  # near-uniform initial policy

    def act(self, h, g, eps):
        """Log-probabilities of the two components and the KL per row."""
        mu, logvar = self.encoder(torch.cat([h, g], -1)).chunk(2, -1)
        logvar = logvar.clamp(MIN_LOGVAR, MAX_LOGVAR)
        z = mu + torch.exp(0.5 * logvar) * eps
        kl = 0.5 * (logvar.exp() + mu * mu - 1.0 - logvar).sum(-1)
        logits = self.logits(self.actor(torch.cat([h, z], -1)))
        return F.log_softmax(logits[:, :N_MOVES], 1), F.log_softmax(logits[:, N_MOVES:], 1), kl

    def value(self, h, g):
        return self.value_head(self.critic(torch.cat([h, g], -1))).squeeze(-1)


def as_rows(x):  # [n, 2, width] float64 numpy -> [n * 2, width] float32 tensor
    return torch.from_numpy(x.reshape(x.shape[0] * x.shape[1], -1)).float()


def update(policy, opt, venv, clock):
    """One A2C update; adds seconds to clock['env'], clock['forward'], clock['backward']."""
    T, N = N_STEPS, ROWS
    obs_b, goal_b, eps_b = torch.zeros(T, N, D), torch.zeros(T, N, G), torch.zeros(T, N, Z)
    act_b = torch.zeros(T, N, 2, dtype=torch.long)
    rew_b, done_b, kl_b = torch.zeros(T, N), torch.zeros(T, N), torch.zeros(T, N)

    # 1. Rollout: T steps of the 32 rows with the current policy.
    obs, goal = as_rows(venv.obs), as_rows(venv.goal)
    for t in range(T):
        t0 = time.perf_counter()
        with torch.no_grad():
            eps = torch.randn(N, Z)
            lp_move, lp_say, kl = policy.act(obs, goal, eps)
            action = torch.cat([torch.multinomial(lp_move.exp(), 1), torch.multinomial(lp_say.exp(), 1)], 1)
        actions = action.numpy()
        t1 = time.perf_counter()
        reward, done = venv.step(actions)
        t2 = time.perf_counter()
        obs_b[t], goal_b[t], eps_b[t], act_b[t], kl_b[t] = obs, goal, eps, action, kl
        r = torch.from_numpy(np.repeat(reward, N_AGENTS)).float()  # the shared reward, on both agents' rows
        d = torch.from_numpy(np.repeat(done, N_AGENTS)).float()
        if done.any():  # time-limit ends: bootstrap from the ended episode's final observation
            with torch.no_grad():
                r = r + GAMMA * d * policy.value(as_rows(venv.final_obs), as_rows(venv.final_goal))
        rew_b[t], done_b[t] = r, d
        obs, goal = as_rows(venv.obs), as_rows(venv.goal)
        clock["env"] += t2 - t1
        clock["forward"] += (t1 - t0) + (time.perf_counter() - t2)

    # 2. n-step returns on r - beta * KL, bootstrapped from V(next observation).
    t0 = time.perf_counter()
    with torch.no_grad():
        ret = policy.value(obs, goal)
        returns = torch.zeros(T, N)
        for t in reversed(range(T)):
            ret = (rew_b[t] - BETA * kl_b[t]) + GAMMA * ret * (1.0 - done_b[t])
            returns[t] = ret
    t1 = time.perf_counter()

    # 3. One gradient step on the whole rollout (the rollout's eps, so the same z).
    h, g, a = obs_b.view(T * N, D), goal_b.view(T * N, G), act_b.view(T * N, 2)
    lp_move, lp_say, kl = policy.act(h, g, eps_b.view(T * N, Z))
    log_prob = lp_move.gather(1, a[:, :1]).squeeze(1) + lp_say.gather(1, a[:, 1:]).squeeze(1)
    entropy = -(lp_move.exp() * lp_move).sum(1) - (lp_say.exp() * lp_say).sum(1)
    adv = returns.view(-1) - policy.value(h, g)
    loss = (-(adv.detach() * log_prob).mean() + VALUE_COEF * adv.pow(2).mean()
            - ENT_COEF * entropy.mean() + BETA * kl.mean())
    opt.zero_grad()
    loss.backward()
    nn.utils.clip_grad_norm_(policy.parameters(), MAX_GRAD_NORM)
    opt.step()
    t2 = time.perf_counter()
    clock["forward"] += t1 - t0
    clock["backward"] += t2 - t1


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--updates", type=int, default=2000, help="timed updates")
    p.add_argument("--warmup", type=int, default=50, help="untimed updates first")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--log-every", type=int, default=500, help="learning progress every N updates; 0: none")
    args = p.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)
    venv = VecEnv(N_ENVS, args.seed)
    policy = Policy()
    opt = torch.optim.RMSprop(policy.parameters(), lr=LR, alpha=RMS_ALPHA, eps=RMS_EPS)
    print(f"reference_a2c: torch {torch.__version__}, numpy {np.__version__}, {torch.get_num_threads()} thread, "
          f"D {D}, G {G}, {ROWS} rows per step, {sum(q.numel() for q in policy.parameters())} parameters")

    def progress(u):
        if args.log_every > 0 and u % args.log_every == 0 and venv.returns:
            print(f"  update {u}: episode return {np.mean(venv.returns):.2f}, "
                  f"final distance {np.mean(venv.distances):.3f} (last {len(venv.returns)} episodes)")

    clock = {"env": 0.0, "forward": 0.0, "backward": 0.0}
    for u in range(1, args.warmup + 1):
        update(policy, opt, venv, clock)
        progress(u)
    clock = {"env": 0.0, "forward": 0.0, "backward": 0.0}
    t0 = time.perf_counter()
    for u in range(1, args.updates + 1):
        update(policy, opt, venv, clock)
        progress(args.warmup + u)
    total = time.perf_counter() - t0
    steps = args.updates * N_STEPS * N_ENVS
    other = total - sum(clock.values())
    print(f"reference_a2c simple_reference: {N_ENVS} envs x {N_STEPS} steps, {args.updates} updates in {total:.2f} s")
    print(f"  {steps / total:.0f} env-steps/s, {args.updates / total:.1f} updates/s")
    print(f"  split: env {100 * clock['env'] / total:.1f}%, forward {100 * clock['forward'] / total:.1f}%, "
          f"backward+optimiser {100 * clock['backward'] / total:.1f}%, other {100 * other / total:.1f}%")


if __name__ == "__main__":
    main()
