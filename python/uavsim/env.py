"""Scheduling environments with the Gymnasium API (docs/python.md, "SchedulingEnv").

One step is one epoch: the action gives each UAV a tower index, or -1 to stay on course; the
reward is the one-step reward (normalized, or the paper's) the epoch realised. Physical (the
default), the simulator flies the epoch; with fast=True the epoch is the scheduler's own
prediction of it (docs/scheduler.md section 3), a few microseconds, for training.

    env = SchedulingEnv("paper", fast=True)
    obs, info = env.reset(seed=1)
    while True:
        action = np.full(env.uavs, -1)               # nobody charges
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break

Gymnasium is not a Debian package: when it can be imported, observation_space and action_space
are its spaces; otherwise they are the same shapes as the Box and Dict below, which the module
defines for itself.
"""
import numpy as np

from . import _uavsim

try:
    import gymnasium
    from gymnasium import spaces as _spaces
except ImportError:  # the module works without it (docs/python.md)
    gymnasium = None
    _spaces = None


class Box:
    """A box of `shape` and `dtype` within [low, high]: gymnasium.spaces.Box's shape, without it."""

    def __init__(self, low, high, shape, dtype):
        self.low, self.high, self.shape, self.dtype = low, high, tuple(shape), np.dtype(dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and x.dtype == self.dtype and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Dict:
    """A dict of named spaces: gymnasium.spaces.Dict's shape, without it."""

    def __init__(self, spaces):
        self.spaces = dict(spaces)

    def __getitem__(self, name):
        return self.spaces[name]

    def contains(self, x):
        return set(x) == set(self.spaces) and all(self.spaces[k].contains(v) for k, v in x.items())

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k}: {v}" for k, v in self.spaces.items()) + ")"


def _box(low, high, shape, dtype):
    if _spaces is not None:
        return _spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    return Box(low, high, shape, dtype)


def _dict(entries):
    return _spaces.Dict(entries) if _spaces is not None else Dict(entries)


def observation_space(uavs, towers, epochs):
    """The observation of M UAVs and N towers: fixed shapes, documented in docs/python.md."""
    inf = np.inf
    return _dict({
        "uav_xyz": _box(-inf, inf, (uavs, 3), np.float32),
        "uav_next_waypoint": _box(-inf, inf, (uavs, 3), np.float32),
        "uav_energy_j": _box(0.0, inf, (uavs,), np.float32),
        "uav_soc": _box(0.0, 1.0, (uavs,), np.float32),
        "uav_buffer_frames": _box(0.0, inf, (uavs,), np.float32),
        "uav_alive": _box(0, 1, (uavs,), np.int8),
        "tower_xyz": _box(-inf, inf, (towers, 3), np.float32),
        "tower_frames": _box(0.0, inf, (towers,), np.float32),
        "tower_free_panels": _box(0, np.iinfo(np.int32).max, (towers,), np.int32),
        "mask": _box(0, 1, (uavs, towers), np.int8),
        "epoch": _box(0, epochs, (1,), np.int32),
    })


def action_space(uavs, towers):
    """A tower index per UAV, -1 to stay on course."""
    return _box(-1, towers - 1, (uavs,), np.int64)


class SchedulingEnv:
    """One scenario's episodes, an epoch a step (docs/python.md, "SchedulingEnv").

    scenario, overrides: as Simulation's. fast: the scheduler's prediction instead of physics.
    reward: "normalized" or "paper"; epsilon: its weight on R_data (default: the scenario's, else
    0.5). An episode is terminated when every epoch of the plan is flown or no UAV is alive, and
    truncated after max_epochs epochs when that is given.

    reset(seed=s) flies the scenario with seed s, exactly as `uavsim run --seed s`; reset() flies
    the seed after the last one, the scenario's own seed first. Masked choices are dropped (that
    UAV stays on course) and named in info["dropped"].
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario="paper", overrides=None, fast=False, reward="normalized", epsilon=None,
                 max_epochs=None):
        self._core = _uavsim._EnvCore(scenario, dict(overrides or {}), bool(fast), epsilon, reward)
        if max_epochs is not None and not (isinstance(max_epochs, int) and max_epochs >= 1):
            raise ValueError(f"max_epochs = {max_epochs!r}; allowed: None or an integer >= 1")
        self.max_epochs = max_epochs
        self.uavs, self.towers, self.epochs = self._core.uavs, self._core.towers, self._core.epochs
        self.fast = self._core.fast
        self.observation_space = observation_space(self.uavs, self.towers, self.epochs)
        self.action_space = action_space(self.uavs, self.towers)
        self._seed = self._core.default_seed - 1
        self._started = False

    def reset(self, seed=None, options=None):
        self._seed = int(seed) if seed is not None else self._seed + 1
        self._core.reset(self._seed)
        self._started = True
        return self._core.observe(), {"seed": self._seed, "epoch": 0}

    def step(self, action):
        if not self._started:
            raise RuntimeError("step() before reset()")
        outcome = self._core.step(_action_list(action, self.uavs))
        return self._core.observe(), outcome.pop("reward"), self._core.terminated, self._truncated(), self._info(outcome)

    def state(self):
        """The scheduler's state of the decision due now, as Simulation.state() gives it."""
        return self._core.state()

    def close(self):
        pass

    def _truncated(self):
        return self.max_epochs is not None and self._core.epoch >= self.max_epochs and not self._core.terminated

    def _ended(self):
        return self._core.terminated or self._truncated()

    def _info(self, outcome):
        outcome.update(seed=self._seed, epoch=self._core.epoch)
        return outcome


class SchedulingVecEnv:
    """n SchedulingEnv stepped together, physical ones on `threads` threads (default: n) with
    the GIL released. Observations stack on a first axis of n. An environment whose episode ends
    starts the next at once (its seed n after the last), and its step's info holds the ended
    episode's "final_observation" and "final_info".

    reset(seed=s) seeds environment k with s + k."""

    def __init__(self, n, scenario="paper", overrides=None, fast=False, reward="normalized", epsilon=None,
                 max_epochs=None, threads=None):
        if n < 1:
            raise ValueError(f"n = {n}; allowed: 1 or more")
        self.envs = [SchedulingEnv(scenario, overrides, fast, reward, epsilon, max_epochs) for _ in range(n)]
        self.num_envs = n
        self.threads = int(threads) if threads else n
        first = self.envs[0]
        self.uavs, self.towers, self.epochs, self.fast = first.uavs, first.towers, first.epochs, first.fast
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space

    def reset(self, seed=None, options=None):
        base = self.envs[0]._seed + 1 if seed is None else int(seed)
        results = [env.reset(seed=base + k) for k, env in enumerate(self.envs)]
        return _stack([o for o, _ in results]), [i for _, i in results]

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs, self.uavs):
            raise ValueError(f"actions of shape {actions.shape}; expected ({self.num_envs}, {self.uavs})")
        rows = [_action_list(a, self.uavs) for a in actions]
        outcomes = _uavsim._step_env_cores([env._core for env in self.envs], rows, self.threads)
        n = self.num_envs
        observations, rewards, infos = [], np.zeros(n), []
        terminated, truncated = np.zeros(n, bool), np.zeros(n, bool)
        for k, (env, outcome) in enumerate(zip(self.envs, outcomes)):
            rewards[k] = outcome.pop("reward")
            info = env._info(outcome)
            terminated[k], truncated[k] = env._core.terminated, env._truncated()
            if env._ended():
                info = {"final_observation": env._core.observe(), "final_info": info}
                env.reset(seed=env._seed + self.num_envs)
                info.update(seed=env._seed, epoch=0)
            observations.append(env._core.observe())
            infos.append(info)
        return _stack(observations), rewards, terminated, truncated, infos

    def close(self):
        pass


def _action_list(action, uavs):
    action = np.asarray(action)
    if action.shape != (uavs,) or not np.issubdtype(action.dtype, np.integer):
        raise ValueError(f"action of shape {action.shape} and dtype {action.dtype}; "
                         f"expected ({uavs},) integers: a tower index per UAV, -1 to stay")
    return action.tolist()


def _stack(observations):
    return {k: np.stack([o[k] for o in observations]) for k in observations[0]}
