"""The scalar env's one-call step (`FloaterBatch.step_one`, `shell.step_one`) equals the
general path (`FloaterBatch.step`, `observe`, the sensors' latency, `member_metrics`) to the
last bit over whole seeded episodes: resets, table refills, time limits, failures, noise,
latency, both floaters, every control, the tether models."""

import pickle

import numpy as np
import pytest

from tether_env.envs import shell
from tether_env.envs.core import check_actions
from tether_env.envs.floater_env import TetheredFloaterEnv
from tether_env.envs.metrics import KEYS, TERMINATIONS, from_row, member

JONSWAP = {"kind": "jonswap", "hs": [0.01, 0.03], "tp": [0.6, 0.7], "gamma": [1.0, 5.0]}
NOISE = {"pitch": 1e-3, "tension": 0.05, "elevation": 1e-3, "damper": 1e-4}


def _general_step(env, action):
    """TetheredFloaterEnv.step as the batch's general calls give it."""
    b = env._batch
    a = check_actions(action, (b.action_dim,)).reshape(1, -1)
    rewards, terms, terminated, truncated = b.step(a, reuse=True)
    obs = b.sensors.push(b.observe(env.np_random))
    metrics = b.member_metrics(0)
    pitch, effort, terminal = terms.values()
    info = {"reward_terms": {"pitch": float(pitch[0]), "effort": float(effort[0]),
                             "terminal": float(terminal[0])},
            "episode_metrics": metrics, "time": metrics["duration"]}
    if b.tracker.counts.max() >= b.tracker.squares.shape[2]:
        b.tracker.grow()
    return obs[0].copy(), float(rewards[0]), bool(terminated[0]), bool(truncated[0]), info


def _same(fast, general):
    """The two steps' outputs are identical (values, types, dict keys in order)."""
    obs_f, obs_g = fast[0], general[0]
    assert obs_f.dtype == obs_g.dtype == np.float32 and obs_f.shape == obs_g.shape
    np.testing.assert_array_equal(obs_f, obs_g)
    assert fast[1:4] == general[1:4]
    assert [type(v) for v in fast[1:4]] == [float, bool, bool]
    assert list(fast[4]) == list(general[4])
    for key in ("reward_terms", "episode_metrics"):
        assert list(fast[4][key].items()) == list(general[4][key].items())
    assert tuple(fast[4]["episode_metrics"]) == KEYS
    assert fast[4]["time"] == general[4]["time"]


def _episodes(kwargs, episodes=2, seed=0, options=None, actions="float32", past_end=0,
              scale=1.5):
    """Run a fast and a general env side by side: `episodes` seeded episodes of random
    actions (a third of them out of range), then `past_end` steps without a reset. Returns
    the steps taken and the terminations seen."""
    fast, general = (TetheredFloaterEnv(**kwargs) for _ in range(2))
    a_fast, a_gen = fast.reset(seed=seed, options=options), general.reset(seed=seed,
                                                                        options=options)
    np.testing.assert_array_equal(a_fast[0], a_gen[0])
    rng = np.random.default_rng(seed + 100)
    k = fast.action_space.shape[0]
    steps, ends = 0, []
    while len(ends) < episodes:
        a = rng.uniform(-scale, scale, k)
        a = a.astype(np.float32) if actions == "float32" else \
            list(a) if actions == "list" else a
        out_f, out_g = fast.step(a), _general_step(general, a)
        _same(out_f, out_g)
        # the batch's own channels after a fast step are this step's, not the reset's
        np.testing.assert_array_equal(fast._batch.raw_channels(),
                                      general._batch.raw_channels())
        steps += 1
        if out_f[2] or out_f[3]:
            ends.append(out_f[4]["episode_metrics"]["termination"])
            if len(ends) < episodes:
                np.testing.assert_array_equal(fast.reset(options=options)[0],
                                              general.reset(options=options)[0])
    for _ in range(past_end):
        a = rng.uniform(-1.0, 1.0, k).astype(np.float32)
        _same(fast.step(a), _general_step(general, a))
    return steps, ends


@pytest.mark.filterwarnings("ignore:.*outside the hydro database")
@pytest.mark.parametrize("floater", ["spm", "tlspar"])
@pytest.mark.parametrize("control", ["damper", "tensioner", "damper_tensioner"])
def test_fast_step_equals_the_general_path_to_the_time_limit(floater, control):
    # 15 s: 300 steps, past several force-table refills and the first elevation block;
    # the ram's random strokes are kept small (at full stroke the tether breaks at once)
    steps, ends = _episodes({"floater": floater, "control": control,
                             "episode_duration": 15.0, "sea": JONSWAP}, episodes=2,
                            scale=1.5 if control == "damper" else 0.2)
    assert steps == 600 and ends == ["time_limit", "time_limit"]


@pytest.mark.parametrize("floater", ["spm", "tlspar"])
def test_fast_step_equals_the_general_path_with_noise_and_latency(floater):
    steps, ends = _episodes({"floater": floater, "control": "damper_tensioner",
                             "episode_duration": 5.0, "obs_noise": NOISE, "obs_latency": 2},
                            episodes=3, seed=4, actions="float64", scale=0.2)
    assert steps == 300 and ends == ["time_limit"] * 3


def test_fast_step_equals_the_general_path_with_latency_alone_and_a_channel_subset():
    _episodes({"control": "damper", "episode_duration": 3.0, "obs_latency": 1,
               "observations": ("pitch", "tension", "elevation_rate")}, actions="list")


@pytest.mark.parametrize("floater", ["spm", "tlspar"])
def test_fast_step_equals_the_general_path_through_failures(floater):
    # a capsize limit just above the initial pitch: episodes fail mid-way
    _, ends = _episodes({"floater": floater, "control": "damper", "episode_duration": 10.0,
                             "max_pitch": 0.02}, options={"initial_pitch": 0.019}, seed=1)
    assert "capsize" in ends
    _, ends = _episodes({"floater": floater, "control": "tensioner", "breaking_load": 1.5,
                         "episode_duration": 2.0}, episodes=3, seed=2)
    assert ends == ["breaking"] * 3


@pytest.mark.parametrize("tether", ["rigid", "lumped"])
def test_fast_step_equals_the_general_path_for_the_other_tethers(tether):
    _episodes({"control": "damper_tensioner", "tether": tether, "episode_duration": 2.0})


def test_fast_step_equals_the_general_path_past_the_episode_end():
    """Stepping on without a reset: the statistics' storage grows (step_one's GROW)."""
    _episodes({"control": "damper", "episode_duration": 1.0}, episodes=1, past_end=60)


@pytest.mark.parametrize("termination", range(len(TERMINATIONS)))
def test_metrics_from_a_row_equal_the_dict_of_arrays_form(termination):
    rng = np.random.default_rng(termination)
    values = list(rng.uniform(-2.0, 2.0, shell.N_METRICS))
    values[KEYS.index("clipped_actions")] = 7.0
    finite = termination % 2 == 0
    if not finite:
        values[1], values[4], values[5] = np.nan, np.inf, -np.inf
    arrays = {k: np.array([v]) for k, v in zip(KEYS, values, strict=False)}
    arrays["clipped_actions"] = np.array([7])
    arrays["termination"] = np.array([TERMINATIONS[termination]], dtype=object)
    out = from_row(values, finite, termination)
    assert out == member(arrays, 0) and tuple(out) == KEYS


@pytest.mark.parametrize("sensing", [{}, {"obs_noise": NOISE, "obs_latency": 1}])
def test_a_pickled_env_steps_on_as_the_general_path(sensing):
    """The compiled step's arrays are gathered again after unpickling (no stale views)."""
    kwargs = {"control": "damper_tensioner", "episode_duration": 5.0, **sensing}
    fast, general = TetheredFloaterEnv(**kwargs), TetheredFloaterEnv(**kwargs)
    fast.reset(seed=5)
    general.reset(seed=5)
    rng = np.random.default_rng(5)
    for k in range(60):
        if k == 30:
            fast = pickle.loads(pickle.dumps(fast))
        a = rng.uniform(-0.2, 0.2, 2).astype(np.float32)
        _same(fast.step(a), _general_step(general, a))
