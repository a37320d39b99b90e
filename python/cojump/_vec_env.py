"""The batched env: ``num_envs`` Co-jump envs stepped in parallel in Rust."""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Union

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import _native
from ._native import ACTION_DIM, DEFAULT_PRESET, METRICS, OBS_DIM, STATE_DIM, EnvError


class VecEnv(VectorEnv):
    """``num_envs`` Co-jump envs (each with Robot L and Robot J) stepped in parallel on
    ``threads`` Rust threads, with the GIL released while they run.

    Shapes (``n = num_envs``; axis 1 is ``[launcher, jumper]``):

    * ``reset(seed=None) -> (obs [n, 2, 52] float32, info)``;
    * ``step(actions [n, 2, 12]) -> (obs [n, 2, 52], rewards [n, 2] float64,
      terminated [n] bool, truncated [n] bool, info)``.

    ``info`` always holds ``"state"`` (the critics' centralized state ``[n, 107]`` float32),
    ``"success"`` (``[n]``, Robot J's latched success of the episode the step belonged to) and
    ``"reward_terms"`` (``[n, 2, 32]``: this step's weighted terms, :data:`cojump.REWARD_TERMS`
    order, summing to the rewards).

    **Autoreset: same-step** (gymnasium's ``AutoresetMode.SAME_STEP``, as in skrl and SB3).
    An env whose episode ends in a step is reset inside that step: ``obs[i]`` and
    ``info["state"][i]`` are the *new* episode's first, while its reward and flags are the
    finished episode's last. On steps where some episode ended, ``info`` also holds

    * ``"final_obs"`` ``[n, 2, 52]`` and ``"final_state"`` ``[n, 107]``: the finished
      episodes' last observations and state (for bootstrapping truncated episodes), rows of
      other envs zero;
    * ``"final_info"``: a dict of ``[n]`` arrays, the paper's metrics
      (:data:`cojump.METRICS`: ``success``, ``mean_height_diff``, ``peak_height_diff``,
      ``target_error`` (NaN without touchdown), ``peak_jumper_height``, ``power_launcher``,
      ``power_jumper``, ``duration``, ``steps``, ``outcome`` (an index into
      :data:`cojump.OUTCOMES`), ``landing_along``, ``landing_across`` (the landing offset
      along and across the launch direction, m; NaN without a landing)) and
      ``"reward_terms"`` ``[n, 2, 32]`` (the
      episode's per-term sums), NaN for other envs;
    * masks ``"_final_obs"``, ``"_final_state"``, ``"_final_info"`` (``[n]`` bool: which envs
      finished), gymnasium's vector-info convention. Unlike gymnasium's ``SyncVectorEnv``
      these are dense arrays, not object arrays.

    **Seeding.** Env ``i`` draws episode ``k`` from ``(seed, i, k)``: the same seed gives the
    same batches at any thread count. ``reset(seed=s)`` rebuilds the envs from ``s`` (the
    curricula and counters restart); ``reset()`` starts the next episodes.

    **Curricula** (``stage="curriculum"``) advance after every step from the counters
    (:meth:`stats`: batch steps, samples, episodes, successes), exactly as in ``cojump
    train``; :meth:`set_stats` sets them (to carry a run's progress over, or to jump ahead),
    :meth:`curricula` and :meth:`task_params` show where they are. ``stage="final"`` runs the
    full task (every curriculum complete), as ``cojump eval``.

    **Zero copy.** Actions given as a C-contiguous float32 ``[n, 2, 12]`` array are read in
    place (other dtypes or layouts are converted first); each output array is written once by
    Rust and handed to numpy without another copy. Arrays returned are new every step.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        config: Union[str, "os.PathLike[str]"] = DEFAULT_PRESET,
        num_envs: int = 64,
        seed: int = 0,
        threads: int = 1,
        backend: str = "native",
        stage: str = "curriculum",
    ):
        self._env = _native.VecEnv(os.fspath(config), num_envs, seed, threads, backend, stage)
        self.num_envs = num_envs
        self.render_mode = None
        clip = np.float32(self._env.action_clip)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, (2, OBS_DIM), np.float32)
        self.single_action_space = spaces.Box(-clip, clip, (2, ACTION_DIM), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (num_envs, 2, OBS_DIM), np.float32)
        self.action_space = spaces.Box(-clip, clip, (num_envs, 2, ACTION_DIM), np.float32)
        #: The critics' centralized state space, one env.
        self.single_state_space = spaces.Box(-np.inf, np.inf, (STATE_DIM,), np.float32)
        self.state_space = spaces.Box(-np.inf, np.inf, (num_envs, STATE_DIM), np.float32)
        self._state: Optional[np.ndarray] = None

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets every env; with ``seed``, rebuilds them from it first (see the class docs)."""
        if seed is not None and not isinstance(seed, (int, np.integer)):
            raise EnvError(f"seed must be one int (env i derives its own stream), got {seed!r}")
        if seed is not None and seed < 0:
            raise EnvError(f"seed must be ≥ 0, got {seed}")
        obs, state = self._env.reset(None if seed is None else int(seed))
        self._state = state
        return obs, {"state": state}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every env with ``actions[i] = [launcher's, jumper's]`` (see the class docs)."""
        a = np.ascontiguousarray(actions, dtype=np.float32)
        obs, state, rewards, terminated, truncated, success, terms, fin = self._env.step(a)
        self._state = state
        info: dict[str, Any] = {"state": state, "success": success, "reward_terms": terms}
        if fin is not None:
            done, final_obs, final_state, metrics, final_terms = fin
            final_info: dict[str, Any] = {name: metrics[k] for k, name in enumerate(METRICS)}
            final_info["success"] = final_info["success"] == 1.0
            final_info["reward_terms"] = final_terms
            info.update(
                final_obs=final_obs,
                _final_obs=done,
                final_state=final_state,
                _final_state=done,
                final_info=final_info,
                _final_info=done,
            )
        return obs, rewards, terminated, truncated, info

    def state(self) -> np.ndarray:
        """The centralized state ``[n, 107]`` of the last reset or step."""
        if self._state is None:
            raise EnvError("no state yet: call reset() first")
        return self._state

    def stagger(self) -> bool:
        """Spreads the envs over the episode after a reset (rsl_rl's random initial episode
        lengths, by zero-action steps that the counters do not count); False, with every env
        freshly reset, when the task's stack does not stand still under zero actions."""
        ok = self._env.stagger()
        return ok

    def stats(self) -> dict[str, int]:
        """The counters the curricula read: ``timesteps`` (batch steps), ``samples``
        (env steps), ``episodes`` and ``successes`` (finished episodes, all envs), and
        ``stage_episodes`` and ``stage_successes`` (those of them begun under the task
        parameters in force when they ended: what a success-rate schedule judges)."""
        return self._env.stats()

    def set_stats(
        self,
        timesteps: Optional[int] = None,
        successes: Optional[int] = None,
        episodes: Optional[int] = None,
        samples: Optional[int] = None,
        stage_episodes: Optional[int] = None,
        stage_successes: Optional[int] = None,
    ) -> None:
        """Sets the counters given and updates the curricula from them, as after a training
        step (the next resets use the new task parameters; curricula never go back). A
        schedule over episode windows (e.g. "≥ 50 % of 256 episodes") counts
        ``stage_episodes`` and ``stage_successes`` and advances at most one stage per window,
        so jumping several stages takes one call per window."""
        for name, v in (("timesteps", timesteps), ("successes", successes),
                        ("episodes", episodes), ("samples", samples),
                        ("stage_episodes", stage_episodes),
                        ("stage_successes", stage_successes)):
            if v is not None and v < 0:
                raise EnvError(f"{name} must be ≥ 0, got {v}")
        self._env.set_stats(timesteps, successes, episodes, samples, stage_episodes,
                            stage_successes)

    def curricula(self) -> list[dict[str, Any]]:
        """Each curriculum: ``name``, ``enabled``, ``stage``, ``num_stages``, ``description``."""
        return [
            dict(name=n, enabled=e, stage=s, num_stages=k, description=d)
            for n, e, s, k, d in self._env.curricula()
        ]

    def task_params(self) -> dict[str, float]:
        """The task parameters the next resets use (gravity, platform ranges, …)."""
        return json.loads(self._env.task_params_json())

    def transitions(self) -> list[dict[str, Any]]:
        """Every curriculum transition so far."""
        return json.loads(self._env.transitions_json())

    @property
    def num_threads(self) -> int:
        return self._env.num_threads

    @property
    def seed(self) -> int:
        return self._env.seed

    @property
    def episode_steps(self) -> Optional[int]:
        """The longest episode in policy steps (``None`` without a time-out)."""
        return self._env.episode_steps

    @property
    def policy_dt(self) -> float:
        return self._env.policy_dt

    def __repr__(self) -> str:
        return (f"VecEnv({self._env.config_name!r}, num_envs={self.num_envs}, "
                f"seed={self.seed}, threads={self.num_threads})")
