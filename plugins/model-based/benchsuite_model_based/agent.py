"""002's model-based agent: the dynamics model, the planner, its replay buffer and training loop."""

from __future__ import annotations

import numpy as np

from benchsuite import Policy

MAX_ROWS = 1 << 13  # (observation, candidate) pairs per forward pass while acting: bounds the memory, and
# passes this small stay in cache (on one CPU thread, 100 x 5000 pairs take ~2.4 s in passes of 8k, ~4 s in 64k)


class DynamicsModel:
    """The MLP ``(obs, action) -> next_obs - obs`` on flattened observations."""

    def __init__(self, observation_space, action_space, net_arch, seed: int):
        import torch as th
        from gymnasium import spaces
        from torch import nn

        self.obs_shape = tuple(observation_space.shape)
        self.obs_dim = int(np.prod(self.obs_shape))
        if isinstance(action_space, spaces.Discrete):
            self.n_actions, self.action_dim = int(action_space.n), int(action_space.n)
        elif isinstance(action_space, spaces.Box):
            self.n_actions, self.action_dim = None, int(np.prod(action_space.shape))
        else:
            raise TypeError(f"model-based handles Discrete and Box action spaces, not {type(action_space).__name__}")
        th.manual_seed(seed)
        layers, width = [], self.obs_dim + self.action_dim
        for hidden in net_arch:
            layers += [nn.Linear(width, int(hidden)), nn.ReLU()]
            width = int(hidden)
        self.net = nn.Sequential(*layers, nn.Linear(width, self.obs_dim))

    def features(self, actions) -> "th.Tensor":  # noqa: F821
        """(K,) action indices or (K, action_dim) vectors -> (K, action_dim) network inputs."""
        import torch as th

        if self.n_actions is not None:
            return th.nn.functional.one_hot(th.as_tensor(actions, dtype=th.int64), self.n_actions).float()
        return th.as_tensor(np.asarray(actions, dtype=np.float32).reshape(-1, self.action_dim))

    def __call__(self, obs, features):
        """Row-wise: (N, obs_dim) and (N, action_dim) -> (N, obs_dim) predicted deltas (training)."""
        import torch as th

        return self.net(th.cat([obs, features], dim=-1))

    def predict_delta(self, obs, features):
        """Every pair: (B, obs_dim) observations x (K, action_dim) candidates -> (B, K, obs_dim).
        Equal to ``self(...)`` on each pair; the first layer is split so each side is computed once."""
        first = self.net[0]
        weight_obs, weight_act = first.weight[:, :self.obs_dim], first.weight[:, self.obs_dim:]
        hidden = (obs @ weight_obs.T + first.bias)[:, None, :] + (features @ weight_act.T)[None, :, :]
        return self.net[1:](hidden)


class Planner(Policy):
    """Batched one-step planning: each observation takes the candidate whose predicted next
    observation has the highest pseudo-reward."""

    deterministic = True

    def __init__(self, model: DynamicsModel, action_space, pseudo_reward, candidates: int, seed: int):
        self.model, self.space, self.pseudo_reward = model, action_space, pseudo_reward
        self.candidates, self.seed = int(candidates), seed
        self.reset(0)

    def reset(self, n: int) -> None:
        self.rng = np.random.default_rng([self.seed, 1])

    def _candidates(self) -> np.ndarray:
        if self.model.n_actions is not None:
            return np.arange(self.model.n_actions)
        low, high = self.space.low.astype(np.float64), self.space.high.astype(np.float64)
        if not (np.isfinite(low).all() and np.isfinite(high).all()):
            raise ValueError("model-based samples continuous candidates uniformly: the Box must be bounded")
        return self.rng.uniform(low, high, (self.candidates, *self.space.shape)).astype(self.space.dtype)

    def act(self, obs: np.ndarray) -> np.ndarray:
        import torch as th

        obs = np.asarray(obs, dtype=np.float32)
        flat = th.as_tensor(obs.reshape(len(obs), -1))
        actions = self._candidates()
        features = self.model.features(actions)
        chunk = max(1, MAX_ROWS // len(actions))  # observations per forward pass
        best = np.empty(len(obs), dtype=np.int64)
        with th.no_grad():
            for start in range(0, len(obs), chunk):
                rows = flat[start:start + chunk]
                predicted = (rows[:, None, :] + self.model.predict_delta(rows, features)).clamp_(-1.0, 1.0)
                scores = self.pseudo_reward(predicted.numpy().reshape(len(rows), len(actions), *self.model.obs_shape))
                best[start:start + chunk] = np.argmax(scores, axis=1)
        if self.model.n_actions is not None:
            return actions[best] + int(self.space.start)
        return actions[best]


class ReplayBuffer:
    """(obs, action, next_obs - obs) rows, preallocated for the whole budget."""

    def __init__(self, capacity: int, model: DynamicsModel, action_space):
        self.obs = np.zeros((capacity, model.obs_dim), dtype=np.float32)
        self.delta = np.zeros((capacity, model.obs_dim), dtype=np.float32)
        discrete = model.n_actions is not None
        self.actions = np.zeros((capacity,) if discrete else (capacity, model.action_dim),
                                dtype=np.int64 if discrete else np.float32)
        self.size = 0

    def add(self, obs, action, next_obs) -> None:
        obs = np.asarray(obs, dtype=np.float32).reshape(-1)
        self.obs[self.size] = obs
        self.actions[self.size] = np.asarray(action).reshape(self.actions.shape[1:])
        self.delta[self.size] = np.asarray(next_obs, dtype=np.float32).reshape(-1) - obs
        self.size += 1


def fit(model: DynamicsModel, buffer: ReplayBuffer, optimizer, updates: int, batch_size: int, rng) -> float:
    """``updates`` Adam steps of the MSE on minibatches from the whole buffer; the last loss."""
    import torch as th

    n = buffer.size
    obs, delta = th.from_numpy(buffer.obs[:n]), th.from_numpy(buffer.delta[:n])
    actions = buffer.actions[:n]
    loss = float("nan")
    for _ in range(updates):
        rows = rng.integers(n, size=min(batch_size, n))
        batch_loss = th.nn.functional.mse_loss(model(obs[rows], model.features(actions[rows])), delta[rows])
        optimizer.zero_grad()
        batch_loss.backward()
        optimizer.step()
        loss = batch_loss.item()
    return loss


def train(ctx) -> Planner:
    import torch as th
    from gymnasium import spaces

    hp = ctx.hyperparameters
    th.manual_seed(ctx.seed)
    rng = np.random.default_rng(ctx.seed)
    space = ctx.action_space
    discrete = isinstance(space, spaces.Discrete)
    model = DynamicsModel(ctx.observation_space, space, hp["net_arch"], ctx.seed)
    optimizer = th.optim.Adam(model.net.parameters(), lr=hp["learning_rate"])
    planner = Planner(model, space, ctx.capability("pseudo_reward"), hp["continuous_candidates"], ctx.seed)
    buffer = ReplayBuffer(ctx.steps, model, space)

    def random_action():
        if discrete:
            return int(rng.integers(space.n))  # an index; the env gets it + space.start
        return rng.uniform(space.low, space.high).astype(space.dtype)

    env = ctx.make_env()
    obs, _ = env.reset(seed=ctx.seed)
    iterations = max(1, min(int(hp["iterations"]), ctx.steps))
    done = 0
    for i in range(iterations):
        steps = ctx.steps * (i + 1) // iterations - done  # equal shares that add up to the budget
        for _ in range(steps):
            action = random_action()
            next_obs, _, terminated, truncated, _ = env.step(action + int(space.start) if discrete else action)
            buffer.add(obs, action, next_obs)
            obs = next_obs
            if terminated or truncated:
                obs, _ = env.reset()
        done += steps
        if buffer.size:
            fit(model, buffer, optimizer, min(int(hp["updates_per_iteration"]), steps), int(hp["batch_size"]), rng)
        ctx.report(done, planner)
    env.close()
    return planner
