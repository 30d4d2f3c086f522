"""The RMA training loop on stable-baselines3's PPO.

Phase 1 — teacher. PPO trains a base policy pi(x_t, a_{t-1}, z_t) where z_t = mu(e_t) encodes the
privileged context e_t (the normalized gravity, friction and stiffness the training envs put in
``info["privileged"]``); mu is an MLP (256-128 hidden units, an 8-d z) trained end to end by the
PPO loss. Alongside it (000: "we concurrently train a privilege information encoder g and a
trajectory encoder f") the adaptation module phi regresses mu(e_t) from the history h_t: the last
k = 50 entries (x_t', a_{t'-1}), t' <= t, of the same rollouts, zero-padded at an episode's start.

Phase 2 — student. pi and mu are frozen; phi keeps regressing mu(e) on rollouts of the *student*
pi(x, a_prev, phi(h)), the policy that is deployed: at evaluation it sees plain observations and
keeps its own history (`Student.reset` / `act`). ``adaptation_fraction`` of the steps go here.

phi follows RMA: each entry -> a 32-unit embedding; three 1-D convolutions over time (32 channels;
kernel/stride 8/4, 5/1, 5/1); a linear head. With k = 50 the stride-4 windows cover 48 entries:
we drop the two oldest, not (as an unpadded convolution would) the two newest. It outputs a diagonal Gaussian q(z | h): the mean is
trained by mean-squared error (RMA's regression), the log-std by the Gaussian negative
log-likelihood of the target around the detached mean, so the variance never pulls the mean.

Information gain (000: I = H(s) - H(s | o)) of the newest entry: I_t = H(q(z | h_{t-1})) -
H(q(z | h_t)), with the closed-form entropy of a diagonal Gaussian, H = sum_i log sigma_i +
(d/2) log(2 pi e), so I_t = sum_i (log sigma_{t-1,i} - log sigma_{t,i}) in nats.

* ``state-representation``: as above.
* ``intrinsic-reward``: phase 1's PPO optimizes the (normalized) reward + intrinsic_scale * I_t.
* ``policy-change``: a task agent (state-representation) and an exploration agent
  (intrinsic-reward, as 000 prescribes) train on half the steps each; the deployed policy acts
  with the exploration agent while its I_t exceeds ``switch_threshold`` nats, else the task agent.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import VecEnvWrapper
from torch import nn

from benchsuite import Policy, artifacts, sb3
from benchsuite.sb3 import state as sb3_state
from benchsuite.artifacts import Artifact
from benchsuite.checkpoints import Saved

VARIANTS = ("state-representation", "intrinsic-reward", "policy-change")


@dataclass
class Settings:
    """The RMA hyper-parameters (the rest of the YAML section goes to PPO)."""

    variant: str = "state-representation"
    z_dim: int = 8
    encoder_hidden: tuple[int, ...] = (256, 128)
    history: int = 50  # k
    embedding: int = 32
    adaptation_fraction: float = 0.2  # of each agent's steps spent in phase 2
    adaptation_lr: float = 5e-4
    adaptation_batch: int = 256
    adaptation_epochs: int = 4
    adaptation_rollout: int = 2048  # phase-2 steps between two fits of phi
    intrinsic_scale: float = 0.1
    switch_threshold: float = 0.05  # nats

    @classmethod
    def split(cls, hp: dict) -> tuple[Settings, dict]:
        ours = {name: hp.pop(name) for name in list(hp) if name in cls.__dataclass_fields__}
        settings = cls(**ours)
        if settings.variant not in VARIANTS:
            raise ValueError(f"rma variant {settings.variant!r}: use one of {VARIANTS}")
        if settings.history < 40:
            raise ValueError(f"rma history {settings.history}: RMA's three convolutions need at least 40 steps")
        return settings, hp


# -- networks -----------------------------------------------------------------------------------
def mlp(n_in: int, hidden, n_out: int) -> nn.Sequential:
    layers, last = [], n_in
    for width in hidden:
        layers += [nn.Linear(last, width), nn.ReLU()]
        last = width
    return nn.Sequential(*layers, nn.Linear(last, n_out))


class ContextEncoder(BaseFeaturesExtractor):
    """[x, a_prev, e] -> [x, a_prev, mu(e)]: the base policy's input with the context encoded."""

    def __init__(self, observation_space, n_context: int, z_dim: int, hidden):
        super().__init__(observation_space, observation_space.shape[0] - n_context + z_dim)
        self.n_context = n_context
        self.mu = mlp(n_context, hidden, z_dim)

    def forward(self, obs: th.Tensor) -> th.Tensor:
        return th.cat([obs[:, :-self.n_context], self.mu(obs[:, -self.n_context:])], dim=1)


class AdaptationModule(nn.Module):
    """phi: a history (n, k, entry) -> the mean and log-std (n, z_dim) of q(z | history)."""

    def __init__(self, n_entry: int, k: int, z_dim: int, embedding: int):
        super().__init__()
        self.embed = nn.Sequential(nn.Linear(n_entry, embedding), nn.ReLU())
        self.convs = nn.Sequential(nn.Conv1d(embedding, 32, 8, stride=4), nn.ReLU(), nn.Conv1d(32, 32, 5), nn.ReLU(),
                                   nn.Conv1d(32, 32, 5), nn.ReLU(), nn.Flatten())
        self.skip = (k - 8) % 4  # oldest entries dropped so that the strided windows end at the newest one
        self.head = nn.Linear(self.convs(th.zeros(1, embedding, k - self.skip)).shape[1], 2 * z_dim)

    def forward(self, history: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        embedded = self.embed(history[:, self.skip:]).transpose(1, 2)
        mean, log_std = self.head(self.convs(embedded)).chunk(2, dim=1)
        return mean, log_std.clamp(-5.0, 2.0)

    @th.no_grad()
    def estimate(self, history: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(z estimate, entropy up to its constant) per row of a numpy history."""
        mean, log_std = self(th.as_tensor(history))
        return mean.numpy(), log_std.sum(dim=1).numpy()


def fit(phi: AdaptationModule, optimizer, mu: nn.Module, histories: np.ndarray, contexts: np.ndarray,
        settings: Settings) -> float:
    """Regress phi's mean onto mu(e) (MSE) and its log-std by the Gaussian NLL; returns the last MSE."""
    h, e = th.as_tensor(histories), th.as_tensor(contexts, dtype=th.float32)
    with th.no_grad():
        target = mu(e)
    mse = float("nan")
    for _ in range(settings.adaptation_epochs):
        for rows in th.randperm(len(h)).split(settings.adaptation_batch):
            mean, log_std = phi(h[rows])
            regression = nn.functional.mse_loss(mean, target[rows])
            nll = nn.functional.gaussian_nll_loss(mean.detach(), target[rows], th.exp(2 * log_std))
            optimizer.zero_grad()
            (regression + nll).backward()
            optimizer.step()
            mse = regression.item()
    return mse


# -- histories ------------------------------------------------------------------------------------
class History:
    """The last k entries (x_t, a_{t-1}) of n parallel episodes, zero before an episode's start."""

    def __init__(self, n: int, k: int, n_entry: int):
        self.buffer = np.zeros((n, k, n_entry), dtype=np.float32)

    def push(self, x: np.ndarray, a_prev: np.ndarray, rows=slice(None)) -> None:
        self.buffer[rows, :-1] = self.buffer[rows, 1:]
        self.buffer[rows, -1] = np.concatenate([x, a_prev], axis=1)

    def clear(self, rows) -> None:
        self.buffer[rows] = 0.0


class PrivilegedHistory(VecEnvWrapper):
    """The training envs as phase 1's PPO sees them: observation [x, a_prev, e], e from
    ``info["privileged"]``. Keeps every env's history, collects (history, e) pairs for phi and, with
    ``intrinsic_scale``, adds phi's information gain to the reward."""

    def __init__(self, venv, n_context: int, settings: Settings, phi: AdaptationModule):
        self.n_x, self.n_a = venv.observation_space.shape[0], venv.action_space.shape[0]
        space = spaces.Box(-np.inf, np.inf, (self.n_x + self.n_a + n_context,), np.float32)
        super().__init__(venv, observation_space=space)
        self.history = History(venv.num_envs, settings.history, self.n_x + self.n_a)
        self.phi, self.intrinsic_scale = phi, 0.0
        self.histories, self.contexts = [], []  # samples for phi since the last fit

    def _reset_contexts(self, rows) -> np.ndarray:
        return np.stack([self.venv.unwrapped.reset_infos[i]["privileged"] for i in rows])

    def reset(self):
        x = self.venv.reset()
        self.a_prev = np.zeros((self.num_envs, self.n_a), dtype=np.float32)
        self.e = self._reset_contexts(range(self.num_envs))
        self.history.clear(slice(None))
        self.history.push(x, self.a_prev)
        self.entropy = self.phi.estimate(self.history.buffer)[1]
        return self._observation(x)

    def _observation(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate([x, self.a_prev, self.e], axis=1).astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        self.a_prev = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, self.n_a)
        self.venv.step_async(actions)

    def step_wait(self):
        x, rewards, dones, infos = self.venv.step_wait()
        done = np.flatnonzero(dones)
        reached = x.copy()  # the observation each action led to (the terminal one where an episode ended)
        for i in done:
            reached[i] = infos[i]["terminal_observation"]
        self.e = np.stack([info["privileged"] for info in infos])
        self.history.push(reached, self.a_prev)
        self.histories.append(self.history.buffer.copy())
        self.contexts.append(self.e.copy())
        if self.intrinsic_scale:
            entropy = self.phi.estimate(self.history.buffer)[1]
            rewards = rewards + self.intrinsic_scale * (self.entropy - entropy)
            self.entropy = entropy
        for i in done:  # bootstrapping values the terminal observation: give it in the policy's space
            infos[i]["terminal_observation"] = np.concatenate([reached[i], self.a_prev[i], self.e[i]]).astype(np.float32)
        if len(done):
            self.a_prev[done] = 0.0
            self.e[done] = self._reset_contexts(done)
            self.history.clear(done)
            self.history.push(x[done], self.a_prev[done], rows=done)
            self.entropy[done] = self.phi.estimate(self.history.buffer[done])[1]
        return self._observation(x), rewards, dones, infos

    def take_samples(self) -> tuple[np.ndarray, np.ndarray]:
        histories, contexts = np.concatenate(self.histories), np.concatenate(self.contexts)
        self.histories, self.contexts = [], []
        return histories, contexts


# -- the deployed policy --------------------------------------------------------------------------
class Student(Policy):
    """pi(x, a_prev, phi(h)) keeping its own history: the adaptive policy the suite evaluates.
    ``gain`` is the information gain of the last observation, per episode. ``policy`` is the PPO
    model's policy, ``normalizer`` its VecNormalize (or None)."""

    def __init__(self, policy, normalizer, phi: AdaptationModule, settings: Settings):
        self.policy, self.normalizer, self.phi, self.settings = policy, normalizer, phi, settings
        self.n_a = policy.action_space.shape[0]
        self.n_entry = policy.observation_space.shape[0] - policy.features_extractor.n_context
        self.low, self.high = policy.action_space.low, policy.action_space.high

    def parts(self, prefix: str) -> Artifact:
        """pi and its statistics (as an sb3 artifact), phi and the settings, array names under ``prefix``."""
        stored = artifacts.from_sb3(self.policy, self.normalizer, True, prefix)
        stored.arrays |= {f"{prefix}phi.{k}": v.detach().numpy() for k, v in self.phi.state_dict().items()}
        stored.meta["settings"] = asdict(self.settings)
        return stored

    @classmethod
    def from_parts(cls, stored: Artifact) -> Student:
        policy, normalizer = artifacts.sb3_policy(stored, classes=(ContextEncoder,))
        settings = Settings(**stored.meta["settings"])
        n_entry = policy.observation_space.shape[0] - policy.features_extractor.n_context  # (x, a_prev)
        phi = AdaptationModule(n_entry, settings.history, settings.z_dim, settings.embedding)
        head = f"{stored.meta['prefix']}phi."
        phi.load_state_dict({k[len(head):]: th.as_tensor(v) for k, v in stored.arrays.items() if k.startswith(head)})
        return cls(policy, normalizer, phi, settings)

    def artifact(self) -> Artifact:
        return Artifact(self.parts("").arrays, {"kind": "plugin", "agents": {"student": self.parts("").meta}})

    @th.no_grad()
    def base_action(self, x: np.ndarray, a_prev: np.ndarray, z: np.ndarray) -> np.ndarray:
        """The base policy's mean action, with z in place of mu(e)."""
        policy = self.policy
        features = th.as_tensor(np.concatenate([x, a_prev, z], axis=1), dtype=th.float32)
        mean = policy.action_net(policy.mlp_extractor.forward_actor(features))
        return np.clip(mean.numpy(), self.low, self.high)

    def reset(self, n: int) -> None:
        self.history = History(n, self.settings.history, self.n_entry)
        self.a_prev = np.zeros((n, self.n_a), dtype=np.float32)
        self.entropy = self.phi.estimate(self.history.buffer)[1]

    def propose(self, obs: np.ndarray) -> np.ndarray:
        """Take in an observation and return this policy's action, without committing to it."""
        x = self.normalizer.normalize_obs(obs) if self.normalizer is not None else obs
        x = np.asarray(x, dtype=np.float32)
        self.history.push(x, self.a_prev)
        z, entropy = self.phi.estimate(self.history.buffer)
        self.gain, self.entropy = self.entropy - entropy, entropy
        return self.base_action(x, self.a_prev, z)

    def commit(self, actions: np.ndarray) -> None:
        self.a_prev = np.asarray(actions, dtype=np.float32)

    def act(self, obs: np.ndarray) -> np.ndarray:
        actions = self.propose(obs)
        self.commit(actions)
        return actions


class Switching(Policy):
    """000's policy change: the exploration agent acts while its information gain exceeds the
    threshold, the task agent otherwise; both keep the history of the actions actually taken."""

    def __init__(self, task: Student, explore: Student, threshold: float):
        self.task, self.explore, self.threshold = task, explore, threshold

    def reset(self, n: int) -> None:
        self.task.reset(n)
        self.explore.reset(n)

    def artifact(self) -> Artifact:
        task, explore = self.task.parts("task/"), self.explore.parts("explore/")
        return Artifact(task.arrays | explore.arrays, {"kind": "plugin", "threshold": self.threshold,
                                                       "agents": {"task": task.meta, "explore": explore.meta}})

    def act(self, obs: np.ndarray) -> np.ndarray:
        task_actions, explore_actions = self.task.propose(obs), self.explore.propose(obs)
        actions = np.where((self.explore.gain > self.threshold)[:, None], explore_actions, task_actions)
        self.task.commit(actions)
        self.explore.commit(actions)
        return actions


# -- training ---------------------------------------------------------------------------------------
class _Phase1(BaseCallback):
    """Report progress and checkpoints to the suite; fit phi on each PPO rollout; save the training
    state between rollouts when the suite asks for checkpoints."""

    def __init__(self, report, fit_phi, save):
        super().__init__()
        self.report, self.fit_phi, self.save = report, fit_phi, save

    def _on_step(self) -> bool:
        self.report(self.num_timesteps)
        return True

    def _on_rollout_start(self) -> None:
        self.save()

    def _on_rollout_end(self) -> None:
        self.fit_phi()


class _Saves:
    """Checkpoints of one cell's agents (policy-change trains two, one after the other): each agent's
    state under its name, a finished agent's final state kept in every later checkpoint. A kill in
    phase 2 resumes from phase 1's last checkpoint."""

    def __init__(self, ctx):
        self.ctx, self.finished = ctx, {}

    def save(self, steps: int, name: str, parts: dict) -> None:
        agents = {**self.finished, name: parts}
        self.ctx.save_checkpoint(steps, tensors={n: p["tensors"] for n, p in agents.items()},
                                 arrays={f"{n}/{k}": v for n, p in agents.items() for k, v in p["arrays"].items()},
                                 meta={"agents": {n: p["meta"] for n, p in agents.items()}, "finished": sorted(self.finished)})

    def saved(self, name: str) -> Saved | None:
        resumed = self.ctx.resumed
        if resumed is None or name not in resumed.meta.get("agents", {}):
            return None
        arrays = {k.split("/", 1)[1]: v for k, v in resumed.arrays.items() if k.startswith(f"{name}/")}
        return Saved(resumed.steps, resumed.tensors[name], arrays, resumed.meta["agents"][name])

    def is_finished(self, name: str) -> bool:
        return self.ctx.resumed is not None and name in self.ctx.resumed.meta.get("finished", [])


def _agent_state(model: PPO, phi: AdaptationModule, optimizer) -> dict:
    parts = sb3_state.state(model)
    parts["tensors"] |= {"phi": phi.state_dict(), "phi.optimizer": optimizer.state_dict()}
    return parts


def _restore_agent(model: PPO, phi: AdaptationModule, optimizer, saved: Saved) -> None:
    sb3_state.restore(model, saved)
    phi.load_state_dict(saved.tensors["phi"])
    optimizer.load_state_dict(saved.tensors["phi.optimizer"])


def train_agent(ctx, settings: Settings, ppo_kwargs: dict, *, steps: int, intrinsic: bool, seed: int,
                report, saves: _Saves, name: str = "agent", offset: int = 0) -> Student:
    """Phases 1 and 2 within ``steps`` environment steps; ``report(steps, student)`` after each step.
    ``name`` and ``offset`` (the cell's steps before this agent's) place it in the cell's checkpoints."""
    n_envs, normalize = ppo_kwargs.pop("n_envs", 1), ppo_kwargs.pop("normalize", False)
    venv = sb3.vec_env(ctx, n_envs, normalize=normalize, gamma=ppo_kwargs.get("gamma", 0.99))
    n_context = len(ctx.task.context_space.randomized)
    with th.random.fork_rng(devices=[]):  # phi's first weights from the agent's seed (PPO seeds torch only when
        th.manual_seed(seed)              # it is built, after phi), the global stream left as it was
        phi = AdaptationModule(venv.observation_space.shape[0] + venv.action_space.shape[0], settings.history,
                               settings.z_dim, settings.embedding)
    optimizer = th.optim.Adam(phi.parameters(), lr=settings.adaptation_lr)
    env = PrivilegedHistory(venv, n_context, settings, phi)
    policy_kwargs = {**ppo_kwargs.pop("policy_kwargs", {}), "features_extractor_class": ContextEncoder,
                     "features_extractor_kwargs": {"n_context": n_context, "z_dim": settings.z_dim,
                                                   "hidden": tuple(settings.encoder_hidden)}}
    model = sb3.quiet(PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0, policy_kwargs=policy_kwargs,
                              **ppo_kwargs))
    student = Student(model.policy, model.get_vec_normalize_env(), phi, settings)
    mu = model.policy.features_extractor.mu

    def fit_phi() -> None:
        if env.histories:
            fit(phi, optimizer, mu, *env.take_samples(), settings)

    def save() -> None:
        if ctx.checkpoint_due():
            saves.save(offset + model.num_timesteps, name, _agent_state(model, phi, optimizer))

    saved = saves.saved(name)
    if saved is not None:
        _restore_agent(model, phi, optimizer, saved)
    finished = saves.is_finished(name)
    env.intrinsic_scale = settings.intrinsic_scale if intrinsic else 0.0
    teacher_steps = steps - round(steps * settings.adaptation_fraction)
    if not finished and model.num_timesteps < teacher_steps:
        model.learn(teacher_steps - model.num_timesteps, callback=_Phase1(lambda t: report(t, student), fit_phi, save),
                    reset_num_timesteps=saved is None)

    # phase 2: pi and mu frozen, observation statistics frozen; phi fits on the student's own rollouts
    model.policy.set_training_mode(False)
    if normalize:
        venv.training = False
    if finished:  # trained to the end before the kill: as it was
        saves.finished[name] = _agent_state(model, phi, optimizer)
        return student
    env.intrinsic_scale = 0.0
    done_steps, obs = model.num_timesteps, env.reset()
    while done_steps < steps:
        for _ in range(min(settings.adaptation_rollout, steps - done_steps) // n_envs or 1):
            x = obs[:, :env.n_x]
            z, _ = phi.estimate(env.history.buffer)
            obs, *_ = env.step(student.base_action(x, env.a_prev, z))
            done_steps += n_envs
            report(done_steps, student)
        fit_phi()
    saves.finished[name] = _agent_state(model, phi, optimizer)
    return student


def load_policy(stored: Artifact) -> Policy:
    """A stored `Student` or `Switching` policy, rebuilt (`benchsuite rescore`)."""
    agents = {name: Student.from_parts(Artifact(stored.arrays, meta)) for name, meta in stored.meta["agents"].items()}
    if set(agents) == {"student"}:
        return agents["student"]
    return Switching(agents["task"], agents["explore"], float(stored.meta["threshold"]))


def train(ctx) -> Policy:
    settings, ppo_kwargs = Settings.split(sb3.hyperparameters(ctx))
    saves = _Saves(ctx)
    if settings.variant != "policy-change":
        intrinsic = settings.variant == "intrinsic-reward"
        return train_agent(ctx, settings, ppo_kwargs, steps=ctx.steps, intrinsic=intrinsic, seed=ctx.seed,
                           report=ctx.report, saves=saves)
    half = ctx.steps // 2
    task = train_agent(ctx, settings, dict(ppo_kwargs), steps=half, intrinsic=False, seed=ctx.seed,
                       report=ctx.report, saves=saves, name="task")
    switching = []  # the exploration agent's checkpoints are scored as the full switching policy

    def report(steps: int, explore: Student) -> None:
        if not switching:
            switching.append(Switching(task, explore, settings.switch_threshold))
        ctx.report(half + steps, switching[0])

    explore = train_agent(ctx, settings, dict(ppo_kwargs), steps=ctx.steps - half, intrinsic=True,
                          seed=ctx.seed + 1, report=report, saves=saves, name="explore", offset=half)
    return Switching(task, explore, settings.switch_threshold)
