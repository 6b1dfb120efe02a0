"""PPO over copo_sdp.VectorEnv in the shape of CleanRL's ppo_continuous_action.py, in numpy.

Every (scene, slot) of the vector env is one of CleanRL's "envs": a slot holds one agent from its
first observation to the step it ends, and another agent later. So the loop is CleanRL's, with
one addition, the mask: a slot takes part in a step only when ``alive`` (it acted), and its
episode ends where ``terminated | truncated`` says (CleanRL's ``next_done``). Scenes whose
episode ended reset on their own on the next step (``episode_reset``), as Gymnasium's vector
envs auto-reset. The networks are small tanh MLPs with hand-written gradients and Adam, so the
example needs nothing but numpy.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/cleanrl_style_ppo.py \
        --scene intersection --iterations 30
"""
import argparse

import numpy as np

import copo_sdp


class Mlp:
    """obs -> tanh(64) -> out, with Adam. forward() keeps what backward() needs."""

    def __init__(self, rng, n_in, n_out, scale_out):
        self.p = {"w1": rng.normal(0, np.sqrt(2 / n_in), (n_in, 64)), "b1": np.zeros(64),
                  "w2": rng.normal(0, scale_out / 8, (64, n_out)), "b2": np.zeros(n_out)}
        self.m = {k: np.zeros_like(v) for k, v in self.p.items()}
        self.v = {k: np.zeros_like(v) for k, v in self.p.items()}
        self.t = 0

    def forward(self, x):
        self.x, self.h = x, np.tanh(x @ self.p["w1"] + self.p["b1"])
        return self.h @ self.p["w2"] + self.p["b2"]

    def backward(self, g_out):
        g = {"w2": self.h.T @ g_out, "b2": g_out.sum(0)}
        g_h = (g_out @ self.p["w2"].T) * (1 - self.h ** 2)
        g["w1"], g["b1"] = self.x.T @ g_h, g_h.sum(0)
        return g

    def adam(self, g, lr, clip=0.5):
        norm = np.sqrt(sum((x ** 2).sum() for x in g.values()))
        self.t += 1
        for k in self.p:
            gk = g[k] * min(1.0, clip / (norm + 1e-8))  # CleanRL's max_grad_norm
            self.m[k] = 0.9 * self.m[k] + 0.1 * gk
            self.v[k] = 0.999 * self.v[k] + 0.001 * gk ** 2
            mh, vh = self.m[k] / (1 - 0.9 ** self.t), self.v[k] / (1 - 0.999 ** self.t)
            self.p[k] -= lr * mh / (np.sqrt(vh) + 1e-5)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default="intersection")
    ap.add_argument("--num-envs", type=int, default=2)
    ap.add_argument("--num-agents", type=int, default=10)
    ap.add_argument("--num-steps", type=int, default=128, help="steps per rollout")
    ap.add_argument("--iterations", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    gamma, lam, clip, epochs, minibatches, lr = 0.99, 0.95, 0.2, 4, 4, 3e-4
    rng = np.random.default_rng(args.seed)
    envs = copo_sdp.VectorEnv(args.scene, num_envs=args.num_envs, seed=args.seed,
                              num_agents=args.num_agents)
    E, M, D = envs.num_envs, envs.max_agents, envs.obs_dim
    N, T = E * M, args.num_steps  # CleanRL's num_envs and num_steps
    actor, critic = Mlp(rng, D, 2, 0.1), Mlp(rng, D, 1, 1.0)
    log_std = np.full(2, -0.5)
    obs_b, act_b = np.zeros((T, N, D)), np.zeros((T, N, 2))
    logp_b, rew_b, val_b = np.zeros((T, N)), np.zeros((T, N)), np.zeros((T, N))
    done_b, mask_b = np.zeros((T, N)), np.zeros((T, N))
    a = envs.reset()
    for it in range(args.iterations):
        ended, successes = 0, 0
        for t in range(T):
            obs = a["obs"].reshape(N, D).astype(np.float64)
            alive = a["alive"].reshape(N).astype(bool)
            mu, value = actor.forward(obs), critic.forward(obs)[:, 0]
            action = mu + np.exp(log_std) * rng.standard_normal(mu.shape)
            logp = (-0.5 * ((action - mu) / np.exp(log_std)) ** 2 - log_std
                    - 0.5 * np.log(2 * np.pi)).sum(1)
            obs_b[t], act_b[t], logp_b[t], val_b[t], mask_b[t] = obs, action, logp, value, alive
            a = envs.step(np.clip(action, -1, 1).reshape(E, M, 2).astype(np.float32))
            # The reward and ending of the agent that acted in each slot (a slot spawning an agent
            # in this step did not act: mask 0 above).
            rew_b[t] = a["rewards"].reshape(N)
            done = (a["terminated"] | a["truncated"]).reshape(N).astype(bool) & alive
            done_b[t] = done
            ended += done.sum()
            successes += (done & (a["termination"].reshape(N) == 1)).sum()
        # GAE over each slot's stream; a slot's next agent starts after its done.
        next_value = critic.forward(a["obs"].reshape(N, D).astype(np.float64))[:, 0]
        adv, last = np.zeros((T, N)), np.zeros(N)
        for t in reversed(range(T)):
            nv = next_value if t == T - 1 else val_b[t + 1]
            nonterminal = 1.0 - done_b[t]
            # A slot that was empty at t+1 has no value there: the stream pauses.
            if t < T - 1:
                nonterminal = nonterminal * mask_b[t + 1]
            delta = rew_b[t] + gamma * nv * nonterminal - val_b[t]
            last = delta + gamma * lam * nonterminal * last
            adv[t] = last
        ret = adv + val_b
        keep = mask_b.reshape(-1).astype(bool)  # only the slots that acted are samples
        b_obs, b_act, b_logp = obs_b.reshape(-1, D)[keep], act_b.reshape(-1, 2)[keep], logp_b.reshape(-1)[keep]
        b_adv, b_ret = adv.reshape(-1)[keep], ret.reshape(-1)[keep]
        n = len(b_obs)
        for _ in range(epochs):
            order = rng.permutation(n)
            for mb in np.array_split(order, minibatches):
                o, act, adv_mb = b_obs[mb], b_act[mb], b_adv[mb]
                adv_mb = (adv_mb - adv_mb.mean()) / (adv_mb.std() + 1e-8)
                mu = actor.forward(o)
                std = np.exp(log_std)
                logp = (-0.5 * ((act - mu) / std) ** 2 - log_std - 0.5 * np.log(2 * np.pi)).sum(1)
                ratio = np.exp(logp - b_logp[mb])
                clipped = (ratio < 1 - clip) & (adv_mb < 0) | (ratio > 1 + clip) & (adv_mb > 0)
                # d(-min(r A, clip(r) A))/d logp = -r A where the unclipped term is the minimum.
                g_logp = np.where(clipped, 0.0, -ratio * adv_mb) / len(mb)
                g_mu = g_logp[:, None] * (act - mu) / std ** 2
                g_log_std = (g_logp[:, None] * (((act - mu) / std) ** 2 - 1)).sum(0)
                actor.adam(actor.backward(g_mu), lr)
                log_std -= lr * np.clip(g_log_std, -1, 1)
                v = critic.forward(o)[:, 0]
                critic.adam(critic.backward(((v - b_ret[mb]) / len(mb))[:, None]), lr)
        print(f"iteration {it:3d} | samples {n:5d} | agents ended {ended:4d} | "
              f"success {successes / max(ended, 1):.3f} | mean reward {b_ret.mean():7.3f}",
              flush=True)


if __name__ == "__main__":
    main()
