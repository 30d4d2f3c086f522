"""Rollout pictures: one evaluation episode of a trained policy as an animated GIF.

Tasks that declare ``renders`` build their envs with ``render_mode="rgb_array"`` (MuJoCo's
offscreen renderer; the evaluator sets ``MUJOCO_GL=egl`` unless it is set, which renders headless
here where OSMesa does not). The runner's evaluator renders one episode after the final evaluation when a sweep
asks for pictures (``benchsuite evaluate --render``); the GIF's file name goes into the record's ``media``
and `benchsuite export` copies the file beside the results, where the leaderboard links it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .policies import Policy

MAX_FRAMES = 60
SIZE = (240, 180)  # width, height of a frame
FPS = 15
COLOURS = 48


def flat_name(key: str) -> str:
    """A run key as one path component: ``task/protocol/algo/budget/seed0`` -> ``task__protocol__...__seed0``."""
    return re.sub(r"[^A-Za-z0-9@+.-]", "_", key.replace("/", "__"))


def file_name(key: str) -> str:
    """The file name of a run's rollout GIF."""
    return flat_name(key) + ".gif"


def render_episode(env, policy: Policy, seed: int) -> list[np.ndarray]:
    """One episode of ``policy`` in ``env`` (built with ``render_mode="rgb_array"``), a frame per step."""
    obs, _ = env.reset(seed=seed)
    policy.reset(1)
    frames, done = [env.render()], False
    while not done:
        obs, _, terminated, truncated, _ = env.step(policy.act(obs[None])[0])
        done = terminated or truncated
        frames.append(env.render())
    return frames


def write_gif(frames: list[np.ndarray], path: Path) -> None:
    """Every k-th frame, at most MAX_FRAMES of them, as a looping GIF at FPS frames per second."""
    from PIL import Image

    every = max(1, -(-len(frames) // MAX_FRAMES))
    rgb = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames[::every]]
    palette = rgb[len(rgb) // 2].quantize(COLOURS, dither=Image.Dither.NONE)  # one palette, no dither: small files
    images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in rgb]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.gif")
    images[0].save(tmp, save_all=True, append_images=images[1:], duration=1000 // FPS, loop=0, optimize=True)
    tmp.replace(path)
