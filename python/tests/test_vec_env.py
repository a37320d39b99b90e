"""cojump.VecEnv: shapes, same-step autoreset, determinism, curricula counters, errors, GIL."""

from __future__ import annotations

import sys
import threading

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import cojump
from conftest import run_cli

N = 6


def rollout(env: cojump.VecEnv, steps: int, seed: int, scale: float = 1.0):
    """`steps` steps with actions from `seed`; everything returned, stacked."""
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed)
    got = {"obs": [obs], "state": [info["state"]], "rew": [], "done": [], "final": []}
    for _ in range(steps):
        a = (scale * rng.standard_normal((env.num_envs, 2, cojump.ACTION_DIM))).astype(np.float32)
        obs, rew, term, trunc, info = env.step(a)
        got["obs"].append(obs)
        got["state"].append(info["state"])
        got["rew"].append(rew)
        got["done"].append(term | trunc)
        got["final"].append(info.get("final_obs"))
    return got


def test_spaces_shapes_and_dtypes():
    env = cojump.VecEnv(num_envs=N, seed=1)
    assert env.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert env.single_observation_space.shape == (2, 52)
    assert env.single_action_space.shape == (2, 12)
    assert env.observation_space.shape == (N, 2, 52)
    obs, info = env.reset()
    assert obs.shape == (N, 2, 52) and obs.dtype == np.float32
    assert info["state"].shape == (N, 107) and info["state"].dtype == np.float32
    # The state starts with both robots' observations.
    np.testing.assert_array_equal(info["state"][:, :52], obs[:, 0])
    np.testing.assert_array_equal(info["state"][:, 52:104], obs[:, 1])
    a = np.zeros((N, 2, 12), np.float32)
    obs, rew, term, trunc, info = env.step(a)
    assert obs.shape == (N, 2, 52) and rew.shape == (N, 2) and rew.dtype == np.float64
    assert term.shape == (N,) and term.dtype == bool and trunc.shape == (N,)
    assert info["reward_terms"].shape == (N, 2, len(cojump.REWARD_TERMS))
    # The weighted terms sum to the rewards.
    np.testing.assert_allclose(info["reward_terms"].sum(axis=2), rew, rtol=1e-9, atol=1e-9)
    assert env.observation_space.contains(obs)
    assert env.stats() == {"timesteps": 1, "samples": N, "episodes": 0, "successes": 0,
                           "stage_episodes": 0, "stage_successes": 0}


def test_same_step_autoreset_reports_the_finished_episode():
    env = cojump.VecEnv(num_envs=N, seed=2)
    rng = np.random.default_rng(0)
    env.reset()
    prev_obs = None
    finished = 0
    for _ in range(400):
        # Large random targets: the robots fall and episodes end early.
        a = (40.0 * rng.standard_normal((N, 2, 12))).astype(np.float32)
        obs, rew, term, trunc, info = env.step(a)
        done = term | trunc
        if done.any():
            assert info["_final_obs"].tolist() == done.tolist()
            fi = info["final_info"]
            for i in range(N):
                if done[i]:
                    finished += 1
                    # The returned obs is the new episode's first, the final one the last.
                    assert not np.array_equal(info["final_obs"][i], obs[i])
                    assert np.isfinite(fi["duration"][i]) and fi["steps"][i] >= 1
                    o = fi["outcome"][i]
                    assert o == int(o) and 0 <= o < len(cojump.OUTCOMES)
                    assert np.isfinite(fi["reward_terms"][i]).all()
                    np.testing.assert_array_equal(
                        info["final_state"][i, :52], info["final_obs"][i, 0]
                    )
                else:
                    assert np.isnan(fi["duration"][i])
                    assert not info["final_obs"][i].any()
        else:
            assert "final_obs" not in info
        prev_obs = obs
        if finished >= 3:
            break
    assert finished >= 3, "no episode ended under large random actions"
    assert prev_obs is not None
    assert env.stats()["episodes"] == finished


def test_same_seed_same_batches_at_any_thread_count():
    a = rollout(cojump.VecEnv(num_envs=N, seed=5, threads=1), 30, seed=11)
    b = rollout(cojump.VecEnv(num_envs=N, seed=5, threads=2), 30, seed=11)
    for k in ("obs", "state", "rew", "done"):
        np.testing.assert_array_equal(np.stack(a[k]), np.stack(b[k]), err_msg=k)
    # reset(seed=...) rebuilds: another env object with another seed gives the same batches
    # once reset with this seed, and another seed differs.
    c = rollout(cojump.VecEnv(num_envs=N, seed=99), 30, seed=11)
    np.testing.assert_array_equal(np.stack(a["obs"]), np.stack(c["obs"]))
    d = rollout(cojump.VecEnv(num_envs=N, seed=5), 30, seed=12)
    assert not np.array_equal(np.stack(a["obs"]), np.stack(d["obs"]))


def test_counters_drive_the_curricula():
    env = cojump.VecEnv(num_envs=2, seed=0)
    env.reset()
    gravity = [c for c in env.curricula() if c["name"] == "gravity"][0]
    assert gravity["enabled"] and gravity["stage"] == 0
    g0 = env.task_params()["gravity"]
    # Episode-window schedules (≥ 50 % of 256 episodes) judge the episodes begun at the
    # stage: the overall counters alone move nothing.
    env.set_stats(episodes=256, successes=256)
    assert [c for c in env.curricula() if c["name"] == "gravity"][0]["stage"] == 0
    # They move at most one stage per window, so the counters climb window by window, every
    # episode a success.
    env.set_stats(stage_episodes=256, stage_successes=256)
    assert env.stats()["stage_episodes"] == 256 and env.stats()["timesteps"] == 0
    assert [c for c in env.curricula() if c["name"] == "gravity"][0]["stage"] == 1
    for k in range(2, 12):
        env.set_stats(timesteps=10**6 * k, episodes=256 * k, successes=256 * k,
                      stage_episodes=256 * k, stage_successes=256 * k)
    assert env.stats()["timesteps"] == 11 * 10**6
    gravity = [c for c in env.curricula() if c["name"] == "gravity"][0]
    assert gravity["stage"] == gravity["num_stages"] - 1
    assert env.task_params()["gravity"] > g0
    assert env.task_params()["gravity"] == pytest.approx(9.81)
    assert any(t["curriculum"] == "gravity" for t in env.transitions())
    # The full task from the start, as `cojump eval`.
    full = cojump.VecEnv(num_envs=2, seed=0, stage="final")
    assert full.task_params()["gravity"] == pytest.approx(9.81)
    with pytest.raises(cojump.EnvError, match="timesteps must be ≥ 0"):
        env.set_stats(timesteps=-1)


def test_errors_are_typed_and_carry_the_cli_message(tmp_path):
    with pytest.raises(cojump.ConfigError) as e:
        cojump.VecEnv("no-such-preset", num_envs=2)
    assert str(e.value).startswith('no config file or preset named "no-such-preset" (presets: ')
    bad = tmp_path / "bad.toml"
    bad.write_text('extends = "aliengo-go1-base"\n[env.jumper]\nkp = -1.0\n')
    with pytest.raises(cojump.ConfigError) as e:
        cojump.VecEnv(bad, num_envs=2)
    assert str(e.value) == f"{bad}: env.jumper: kp and kd must be finite and ≥ 0"
    # The CLI prints the same message.
    r = run_cli("task", "--config", str(bad))
    assert r.returncode == 2 and r.stderr.strip() == f"error: {e.value}"
    with pytest.raises(cojump.EnvError, match="num_envs must be ≥ 1"):
        cojump.VecEnv(num_envs=0)
    with pytest.raises(cojump.ConfigError, match="native backend only"):
        cojump.VecEnv(num_envs=1, backend="mujoco")
    env = cojump.VecEnv(num_envs=2, seed=0)
    with pytest.raises(cojump.EnvError, match="step before reset"):
        env.step(np.zeros((2, 2, 12), np.float32))
    env.reset()
    with pytest.raises(cojump.EnvError, match=r"expected shape \(2, 2, 12\), got \[3, 2, 12\]"):
        env.step(np.zeros((3, 2, 12), np.float32))
    a = np.zeros((2, 2, 12), np.float32)
    a[1, 1, 4] = np.nan
    with pytest.raises(cojump.EnvError) as e:
        env.step(a)
    assert str(e.value) == "env 1: jumper action[4] is not finite (NaN)"
    # A failed batch must be reset before it steps again; then it works.
    with pytest.raises(cojump.EnvError, match="step before reset"):
        env.step(np.zeros((2, 2, 12), np.float32))
    env.reset()
    env.step(np.zeros((2, 2, 12)))  # float64 is converted
    assert issubclass(cojump.ConfigError, cojump.CojumpError)


def test_the_gil_is_released_while_stepping():
    env = cojump.VecEnv(num_envs=16, seed=0, threads=1)
    env.reset()
    a = np.zeros((16, 2, 12), np.float32)
    started, stop = threading.Event(), threading.Event()

    def stepper():
        started.set()
        for _ in range(40):
            env.step(a)
        stop.set()

    old = sys.getswitchinterval()
    # With a 10 s switch interval a thread that holds the GIL keeps it through its whole loop,
    # so this thread would wake from `started.wait()` only once the stepper is done; it wakes
    # mid-loop because each step runs in Rust without the GIL.
    sys.setswitchinterval(10.0)
    try:
        t = threading.Thread(target=stepper)
        t.start()
        started.wait()
        mid_loop = not stop.is_set()
        stop.wait()
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert mid_loop
