"""The obstacle course (001, ch. 4) around a gymnasium MuJoCo body: Humanoid-v5 or Walker2d-v5.

The body env is built once from its own XML plus 11 box geoms in the world body (so the robot's
observation keeps its size). A new course (``set_context({"course": seed})``) moves and resizes
those geoms in place: ``geom_pos``, ``geom_size`` and the derived ``geom_rbound``/``geom_aabb``
that MuJoCo reads (stale ones make its mid-phase silently miss collisions). No XML parse
or recompile after construction (see ``_course_xml`` for the one compile-time subtlety).

Reward (001 Sec. 4.3.1), the product of three terms in [0, 1], from MuJoCo quantities:

* ``look_at_target`` = (cos(theta) + 1) / 2, theta between the torso's forward axis (the first
  column of ``data.xmat`` of the torso body, 3-D) and the horizontal unit vector from the torso to
  the goal;
* ``match_speed`` = 1 - (D / target_speed)^2, with D = |v - target_speed| clipped to
  [0, target_speed] and v the torso's horizontal velocity toward the goal over the step (root
  position difference / dt);
* ``distance_traveled`` = min(1, sqrt(progress / goal_distance + 0.01)), with progress the
  torso's distance along the track, clipped to [0, goal_distance].

Observation: the body env's own observation, then the distance to the goal (1), then 3 values of the
next uncleared obstacle (the goal, as a flat obstacle, once all are cleared). ``obstacle_frame``:
``"track"`` (the v0 tasks): its position along and across the track relative to the torso, and its
height (a low box's top, a bar's clearance); ``"thesis"`` (v1, 001 Sec. 4.4.1: "its coordinates on the
y and z axes, as well as its height", Unity's y up and z forward): its distance ahead of the torso, the
height of its centre, and its own vertical extent. ``obstacle_obs=False`` (the task's
``no-obstacle-obs`` regime) drops those 3.
"""

from __future__ import annotations

import bisect
import hashlib
import math
import os
import tempfile
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.wrappers import TimeLimit

from benchsuite.specs import load_object

from .bodies import BODIES, STATIC, Body
from .course import Course, generate

HEIGHTS = ("low_height", "bar_clearance")  # context parameters only evaluation grids set

N_OBSTACLES = 11
# The picture's camera: from the side, 6 m away, 1.5 m ahead and 10 degrees down, the obstacles ahead in
# view. In the world body with mode "trackcom" it keeps that offset from the centre of mass of all that
# moves (the body), so it follows the body along the track. Named and passed explicitly: gymnasium's
# renderer ignores a body env's own "track" camera and renders a free camera that stays at the start.
CAMERA = '<camera name="course" mode="trackcom" pos="1.5 -5.9 2.05" xyaxes="1 0 0 0 0.17 0.98"/>'
COLOURS = np.array([[0.85, 0.45, 0.2, 1.0], [0.25, 0.45, 0.85, 1.0]])  # by kind: LOW, HIGH


def look_at_target(heading, to_goal) -> float:
    """(cos(angle between two unit vectors) + 1) / 2."""
    return (sum(h * g for h, g in zip(heading, to_goal)) + 1.0) / 2.0


def match_speed(velocity: float, target: float) -> float:
    d = min(abs(velocity - target), target)
    return 1.0 - (d / target) ** 2


def distance_traveled(progress: float, goal_distance: float) -> float:
    return min(1.0, math.sqrt(min(max(progress, 0.0), goal_distance) / goal_distance + 0.01))


def _xyz(v) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _course_xml(body: Body) -> str:
    """The body's XML with 11 obstacle boxes and a goal marker in the world body, written once to a
    temporary file named by its content (gymnasium's MujocoEnv loads from a path).

    Each box is compiled at its *envelope*, the region it can occupy on any course: MuJoCo builds
    the world body's bounding-volume tree (``bvh_aabb``, its mid-phase) once, at compile time, so
    a leaf smaller than where the box later moves would hide real contacts. Envelopes keep the
    tree conservative; ``set_context`` then writes each box's true size and bounds."""
    source = (Path(gym.envs.mujoco.__file__).parent / "assets" / body.xml).read_text()
    centres, half = body.layout.envelopes()
    geoms = "".join(f'<geom name="obstacle{i}" type="box" pos="{_xyz(c)}" size="{_xyz(h)}" contype="0" '
                    'conaffinity="1" condim="3"/>' for i, (c, h) in enumerate(zip(centres, half)))
    goal = f'<site name="goal" type="cylinder" pos="{body.layout.goal_x} 0 0.01" size="0.3 0.01" rgba="0.2 0.8 0.2 0.6"/>'
    text = source.replace("</worldbody>", geoms + goal + CAMERA + "</worldbody>", 1)
    path = Path(tempfile.gettempdir()) / f"benchsuite-course-{hashlib.sha256(text.encode()).hexdigest()[:12]}.xml"
    if not path.exists():
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        tmp.replace(path)  # atomic: parallel workers never read a half-written file
    return str(path)


class ObstacleCourseEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, context: dict | None = None, *, body: str = "walker", obstacle_obs: bool = True,
                 obstacle_frame: str = "track", target_speed: float | None = None, render_mode: str | None = None,
                 **body_kwargs):
        if body not in BODIES:
            raise ValueError(f"obstacle courses have the bodies {sorted(BODIES)}, not {body!r}")
        if obstacle_frame not in ("track", "thesis"):
            raise ValueError(f"obstacle_frame is 'track' or 'thesis', not {obstacle_frame!r}")
        self.obstacle_frame = obstacle_frame
        self.profile = BODIES[body]
        self.layout = self.profile.layout
        self.target_speed = float(target_speed or self.profile.target_speed)
        self.obstacle_obs = obstacle_obs
        self.body = load_object(self.profile.env_class)(
            xml_file=_course_xml(self.profile), terminate_when_unhealthy=False, render_mode=render_mode,
            **{"camera_name": "course", **self.profile.kwargs, **body_kwargs})
        self.render_mode = render_mode
        self._goal_x, self._planar = self.layout.goal_x, self.profile.planar
        self._dt = self.body.dt  # a property that multiplies on every call
        model = self.body.model
        self._geoms = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"obstacle{i}")
                                for i in range(N_OBSTACLES)])
        self._torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
        # The mid-phase's bounding-volume trees cost more than they save against 12 world geoms (about
        # 10% of a step); collisions found are the same without it (its trees only filter pairs).
        model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
        base = self.body.observation_space
        extra = 4 if obstacle_obs else 1
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (base.shape[0] + extra,), np.float64)
        self.action_space = self.body.action_space
        self.set_context(context or {"course": STATIC})

    # -- the course as a context ----------------------------------------------------------------
    def set_context(self, context: dict) -> None:
        if "course" not in context or not set(context) <= {"course", *HEIGHTS}:
            raise ValueError("an obstacle-course context is {'course': seed} (and, on a grid, low_height and "
                             f"bar_clearance); got {sorted(context)}")
        self.context = {k: float(v) for k, v in context.items()}
        self.course: Course = generate(self.layout, int(np.floor(context["course"])),
                                       **{k: context[k] for k in HEIGHTS if k in context})
        self._far_edges = self.course.far_edge().tolist()  # ascending: slots keep their order
        centres, half = self.course.boxes()
        self._obstacles = list(zip(self.course.x.tolist(), self.course.height.tolist()))  # the track frame's
        self._extents = list(zip(self.course.x.tolist(), centres[:, 2].tolist(), (2 * half[:, 2]).tolist()))
        model, g = self.body.model, self._geoms
        model.geom_pos[g] = centres
        model.geom_size[g] = half
        model.geom_rbound[g] = np.linalg.norm(half, axis=1)
        model.geom_aabb[g] = np.concatenate([np.zeros_like(half), half], axis=1)
        model.geom_rgba[g] = COLOURS[self.course.kind]

    # -- state (plain floats: this runs every step) -----------------------------------------------
    def _position(self) -> tuple[float, float]:
        """The torso's (x, y) on the track."""
        qpos = self.body.data.qpos
        return (qpos.item(0), 0.0) if self._planar else (qpos.item(0), qpos.item(1))

    def cleared(self) -> int:
        """Obstacles whose far edge the torso has passed."""
        return bisect.bisect_left(self._far_edges, self._position()[0])

    def _observe(self, body_obs: np.ndarray, x: float, y: float, cleared: int) -> np.ndarray:
        extra = [math.hypot(self._goal_x - x, y)]
        if self.obstacle_obs and self.obstacle_frame == "thesis":
            ox, centre, extent = self._extents[cleared] if cleared < N_OBSTACLES else (self._goal_x, 0.0, 0.0)
            extra += [ox - x, centre, extent]
        elif self.obstacle_obs:
            ox, height = self._obstacles[cleared] if cleared < N_OBSTACLES else (self._goal_x, 0.0)
            extra += [ox - x, -y, height]
        return np.concatenate((body_obs, extra))

    def _info(self, info: dict, x: float, cleared: int) -> dict:
        info.update(success=float(x >= self._goal_x), cleared=float(cleared), cleared_fraction=cleared / N_OBSTACLES,
                    distance=x)
        return info

    def _observation_and_info(self, body_obs: np.ndarray, info: dict) -> tuple[np.ndarray, dict]:
        (x, y), cleared = self._position(), self.cleared()
        return self._observe(body_obs, x, y, cleared), self._info(info, x, cleared)

    # -- gymnasium ------------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self._observation_and_info(*self.body.reset(seed=seed, options=options))

    def _advance(self, action) -> np.ndarray:
        """The body's step without the reward and info gymnasium computes for it, which the course replaces
        (its centre of mass twice, its contact forces: about a fifth of a humanoid's step). The physics and
        the observation are gymnasium's own calls, so they are bit for bit those of ``self.body.step``."""
        self.body.do_simulation(action, self.body.frame_skip)
        return self.body._get_obs()

    def step(self, action):
        x0, y0 = self._position()
        body_obs = self._advance(action)
        x, y = self._position()
        dx, dy = self._goal_x - x, -y
        distance = math.hypot(dx, dy) + 1e-12
        ux, uy = dx / distance, dy / distance  # the horizontal unit vector to the goal
        velocity = ((x - x0) * ux + (y - y0) * uy) / self._dt
        xmat = self.body.data.xmat[self._torso]  # row-major: the torso's forward (local x) axis is 0, 3, 6
        look = look_at_target((xmat.item(0), xmat.item(3), xmat.item(6)), (ux, uy, 0.0))
        speed = match_speed(velocity, self.target_speed)
        progress = distance_traveled(x, self._goal_x)
        info = {"look_at_target": look, "match_speed": speed, "distance_traveled": progress}
        obs, info = self._observation_and_info(body_obs, info)
        terminated = x >= self._goal_x or not self.body.is_healthy
        return obs, look * speed * progress, terminated, False, info

    def render(self):
        return self.body.render()

    def close(self):
        self.body.close()


def make(context: dict | None = None, *, interface: str = "direct", body: str = "walker", **kwargs):
    if interface != "direct":
        raise ValueError(f"obstacle courses offer only the 'direct' interface, not {interface!r}")
    return TimeLimit(ObstacleCourseEnv(context, body=body, **kwargs), BODIES[body].episode_steps)


def make_humanoid(context: dict | None = None, **kwargs):
    return make(context, body="humanoid", **kwargs)


def make_walker(context: dict | None = None, **kwargs):
    return make(context, body="walker", **kwargs)
