"""The scalar reset's one-member paths (floats instead of arrays of one) equal the batch
paths bit for bit: each function's single row against the same row of a batch of many, and
seeded episodes of every env id reset one member at a time against batch resets.

The batch paths are the reference: their arrays of m > 1 rows never take the one-member
branches. Inputs are random draws over wide ranges, so the comparisons are not of a few
hand-picked values.
"""

import gymnasium as gym
import numpy as np
import pytest

import tether_env.envs.registration  # noqa: F401  (registers the ids)
from tether_env.analysis.online import bandpass_sections_batch
from tether_env.config import geometry
from tether_env.config.floater import load_floater
from tether_env.config.geometry import Section
from tether_env.dynamics.model import _statics, build_model
from tether_env.envs.floater_env import TetheredFloaterVectorEnv
from tether_env.errors import ConfigError
from tether_env.numerics import pairwise_sum
from tether_env.waves import dispersion, limits, spectra
from tether_env.waves.synthesis import spectral_bands, synthesise_many

ENV_IDS = ["SPMDamper-v1", "SPMTensioner-v1", "SPMDamperTensioner-v1", "TLSPARDamper-v1",
           "TLSPARTensioner-v1", "TLSPARDamperTensioner-v1"]


def _same(a, b):
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert np.signbit(np.asarray(a)).tolist() == np.signbit(np.asarray(b)).tolist()


def test_pairwise_sum_adds_in_numpys_order():
    rng = np.random.default_rng(0)
    for n in list(range(0, 300)) + [1000, 4097]:
        for _ in range(20):
            a = rng.standard_normal(n) * 10.0 ** rng.integers(-8, 9, n)
            if rng.random() < 0.1:
                a[:] = -0.0
            _same(pairwise_sum(a.tolist()), np.sum(a))


@pytest.mark.parametrize("hull", ["spm", "tlspar", "nine sections"])
def test_one_draft_hydrostatics_equal_the_array_functions(hull):
    rng = np.random.default_rng(1)
    if hull == "nine sections":  # pairwise summation from 8 terms on
        sections = tuple(Section(d, h) for d, h in zip(rng.uniform(0.1, 2, 9),
                                                         rng.uniform(0.1, 1, 9), strict=True))
        cog = 1.0
    else:
        cfg = load_floater(hull)
        sections, cog = cfg.sections, cfg.cog_height
    top = geometry.total_height(sections)
    drafts = rng.uniform(0, top, 3000)
    drafts = drafts[(drafts > 0) & (drafts < top)]
    volume = geometry.submerged_volume(sections, drafts)
    gm = geometry.metacentric_height(sections, drafts, cog)
    area = geometry.waterplane_area(sections, drafts)
    for k, d in enumerate(drafts.tolist()):
        assert geometry.installed(sections, d, cog) == (volume[k], gm[k], area[k])


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_one_installation_and_its_parameter_row_equal_a_batch_row(name):
    cfg = load_floater(name)
    t0 = cfg.tether.pretension
    p = np.random.default_rng(2).uniform(0.96 * t0, 1.04 * t0, 200)
    batch = cfg.installations(p)
    for tether in ("elastic", "lumped"):
        model = build_model(cfg, tether=tether)
        rows = model.params_many(batch)
        for k, x in enumerate(p.tolist()):
            one = cfg.installations([x])
            for field in ("pretension", "draft", "length", "buoyancy", "gm0",
                          "waterplane_area"):
                _same(getattr(one, field)[0], getattr(batch, field)[k])
            _same(model.params_many(one)[0], rows[k])
    st = _statics(cfg, batch.buoyancy - cfg.weight, batch.length)
    for k in range(20):
        one = _statics(cfg, float(batch.buoyancy[k] - cfg.weight), float(batch.length[k]))
        for key, value in one.items():
            _same(value, st[key][k])


@pytest.mark.parametrize("factor", [0.1, 2.0, 1e20, -1.0, np.nan, np.inf])
def test_one_bad_pretension_raises_the_error_of_with_pretension(factor):
    cfg = load_floater("spm")
    p = factor * cfg.tether.pretension
    with pytest.raises(ConfigError) as one:
        cfg.installations([p])
    with pytest.raises(ConfigError) as scalar:
        cfg.with_pretension(p)
    assert str(one.value) == str(scalar.value)


@pytest.mark.parametrize("dt", [0.05, 0.01, 0.005])
def test_one_band_pass_design_equals_its_row_of_a_batch(dt):
    rng = np.random.default_rng(3)
    centre = rng.uniform(0.3, 40, 3000)
    half = centre * rng.uniform(0.02, 0.4, 3000)
    keep = centre + half < np.pi / dt
    centre, half = centre[keep], half[keep]
    batch = bandpass_sections_batch(centre, half, dt)
    for k in range(centre.size):
        _same(bandpass_sections_batch(centre[k:k + 1], half[k:k + 1], dt)[0], batch[k])


def test_a_band_beyond_nyquist_still_raises_for_one_band():
    with pytest.raises(ValueError, match="Nyquist"):
        bandpass_sections_batch(np.array([60.0]), np.array([10.0]), 0.05)


@pytest.mark.parametrize("depth", [0.4, 3.0, 60.0, 1e4, None])
def test_one_wavenumber_and_breaking_ratio_equal_their_batch_element(depth):
    rng = np.random.default_rng(4)
    w = np.concatenate([[0.0, 1e-9, 1e-6], rng.uniform(0, 30, 1500),
                        10 ** rng.uniform(-8, 2, 500)])
    k = dispersion.wavenumber_each(w, depth)
    regular = rng.random(w.size) < 0.5
    freq = np.where(regular, w + 0.01, 2 * np.pi / (w + 0.01))
    height = rng.uniform(0, 1, w.size)
    ratio = limits.breaking_ratios(regular, height, freq, depth)
    for q in range(w.size):
        _same(dispersion.wavenumber_each(w[q:q + 1], depth)[0], k[q])
        _same(limits.breaking_ratios(regular[q:q + 1], height[q:q + 1], freq[q:q + 1],
                                     depth)[0], ratio[q])


@pytest.mark.parametrize("family", ["jonswap", "pm"])
def test_one_spectrums_band_and_synthesis_equal_its_batch_row(family):
    rng = np.random.default_rng(5)
    m = 300
    hs, tp = rng.uniform(0.005, 0.1, m), rng.uniform(0.4, 3.0, m)
    if family == "jonswap":
        members = [spectra.Jonswap(h, t, g) for h, t, g in
                   zip(hs, tp, rng.uniform(1, 7, m), strict=True)]
    else:
        members = [spectra.PiersonMoskowitz(h, t) for h, t in zip(hs, tp, strict=True)]
    batch = spectra.SpectrumBatch.of(members)
    lo, hi = spectral_bands(batch)
    omega, amplitude, phase = synthesise_many(batch, [np.random.default_rng(k)
                                                      for k in range(m)], 80)
    for k, sp in enumerate(members):
        one = spectra.SpectrumBatch.of([sp])
        l1, h1 = spectral_bands(one)
        _same(l1[0], lo[k])
        _same(h1[0], hi[k])
        o1, a1, p1 = synthesise_many(one, [np.random.default_rng(k)], 80)
        _same(o1[0], omega[k])
        _same(a1[0], amplitude[k])
        _same(p1[0], phase[k])


def _options(w1):
    return [None,
            {"sea": {"kind": "regular", "omega": 2.0 * w1, "amplitude": 0.004},
             "pretension_fraction": 1.02},
            {"sea": {"kind": "jonswap", "hs": [0.004, 0.02], "tp": 2 * np.pi / (2 * w1),
                     "gamma": [1.0, 6.0]}, "initial_pitch": 0.01},
            {"sea": {"kind": "pm", "hs": 0.01, "tp": 2 * np.pi / (1.9 * w1)}},
            {"sea": {"kind": "mixture", "seas": [
                {"kind": "regular", "omega_ratio": [1.8, 2.2], "amplitude": [0.002, 0.006]},
                {"kind": "jonswap", "hs": 0.01, "tp": [2 * np.pi / (2.2 * w1),
                                                       2 * np.pi / (1.8 * w1)]}]}}]


def _member(b, i):
    t = b.tracker
    return [b.sim.y[i], b.sim.params[i], b.sim.tables[i], b._eta[:, i], b._sea.sizes[i],
            b._sea.omega[i, :b._sea.sizes[i]], b._sea.phase[i, :b._sea.sizes[i]],
            b._sea.c_re[i, :, :b._sea.sizes[i]], b._sea.c_im[i, :, :b._sea.sizes[i]],
            b._sea.amplitude[i, :, :b._sea.sizes[i]], t.sections[i], b.pretension[i]]


@pytest.mark.filterwarnings("ignore:.*outside the hydro database")
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_scalar_resets_equal_the_members_of_a_batch_reset(env_id):
    """gym.make's env (one member: the fast paths) against a vector env resetting all
    members together (the batch paths), seeded, over the default seas and every sea kind of
    the reset options, then twice more unseeded (the generators go on)."""
    env = gym.make(env_id)
    b = env.unwrapped._batch
    opts = _options(b.w1) * 2
    seeds = list(range(30, 30 + len(opts)))
    vec = TetheredFloaterVectorEnv(len(opts), settings=b.settings)
    snapshots = []
    for r in range(3):
        vobs, _ = vec.reset(seed=seeds if r == 0 else None, options=opts)
        snapshots.append((vobs.copy(), [vec.describe(q) for q in range(len(opts))],
                          [[np.copy(x) for x in _member(vec._batch, q)]
                           for q in range(len(opts))]))
    for q, (seed, o) in enumerate(zip(seeds, opts, strict=True)):
        for r, (vobs, infos, members) in enumerate(snapshots):
            obs, info = env.reset(seed=seed if r == 0 else None, options=o)
            _same(obs, vobs[q])
            assert info == infos[q]
            for x, y in zip(_member(b, 0), members[q], strict=True):
                _same(x, y)
    env.close()


@pytest.mark.parametrize("env_id", ["SPMDamperTensioner-v1", "TLSPARTensioner-v1"])
def test_vector_autoresets_one_member_at_a_time_equal_batch_autoresets(env_id):
    """Three one-member vector envs (every autoreset takes the one-member paths) against one
    vector env of three (its members end together and are reset as a batch): the same
    observations, rewards and ends over several episodes."""
    settings = gym.make(env_id).unwrapped.settings
    horizon, steps, seeds = 30, 100, [3, 4, 5]
    acts = np.random.default_rng(6).uniform(-1, 1, (steps, 3, 2 if "Damper" in env_id
                                                    else 1)).astype(np.float32)
    big = TetheredFloaterVectorEnv(3, settings=settings, max_episode_steps=horizon)
    small = [TetheredFloaterVectorEnv(1, settings=settings, max_episode_steps=horizon)
             for _ in seeds]
    out_big = [(big.reset(seed=seeds)[0],)]
    out_small = [(np.concatenate([e.reset(seed=[s])[0] for e, s in zip(small, seeds,
                                                                        strict=True)]),)]
    for k in range(steps):
        out_big.append(big.step(acts[k])[:4])
        parts = [e.step(acts[k, q:q + 1]) for q, e in enumerate(small)]
        out_small.append(tuple(np.concatenate([p[j] for p in parts]) for j in range(4)))
    ends = sum(int(np.count_nonzero(x[2] | x[3])) for x in out_big[1:])
    assert ends >= 6  # several autoresets happened
    for x, y in zip(out_big, out_small, strict=True):
        for u, v in zip(x, y, strict=True):
            _same(u, v)


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_one_seas_force_coefficients_equal_the_complex_array_path(name):
    from tether_env.hydro import database
    from tether_env.waves.excitation import excitation_coefficients_many, excitation_parts_one

    cfg = load_floater(name)
    db = database.load_for(cfg)
    rng = np.random.default_rng(7)
    lo, hi = float(db.omega[0]), float(db.omega[-1])
    for trial in range(200):
        w = rng.uniform(0.5 * lo, 1.5 * hi, 60)
        w[:3] = db.omega[[0, 5, -1]]  # grid points and both ends exactly
        a = rng.uniform(0, 0.01, 60) * (rng.random(60) < 0.9)  # some padding zeros
        if trial % 2:  # inside the grid only: nothing to warn about
            w = np.clip(w, lo, hi)
        with pytest.warns(UserWarning, match="outside") if trial % 2 == 0 else \
                _no_warning():
            ref = excitation_coefficients_many(w[None], a[None], cfg.water_depth, db)[0]
        re, im = np.empty((3, 64)), np.empty((3, 64))
        with pytest.warns(UserWarning, match="outside") if trial % 2 == 0 else \
                _no_warning():
            excitation_parts_one(w, a, cfg.water_depth, db, re, im)
        _same(re[:, :60], ref.real.T)
        _same(im[:, :60], ref.imag.T)


def _no_warning():
    import warnings
    from contextlib import contextmanager

    @contextmanager
    def none():
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            yield

    return none()


@pytest.mark.parametrize("depth", [0.4, 3.0, 60.0, 1e4])
def test_one_frequencys_wavenumber_equals_the_elementwise_batch(depth):
    rng = np.random.default_rng(8)
    w = np.concatenate([[0.0, 1e-9], rng.uniform(0, 30, 1000)])
    k = dispersion.wavenumber_each(np.concatenate([w, [1.0]]), depth)  # the array path
    for q, x in enumerate(w.tolist()):
        one = dispersion.wavenumber(x, depth)
        assert type(one) is np.float64
        _same(one, k[q])
        _same(dispersion.wavenumber(np.array([x]), depth), k[q:q + 1])


def test_checked_reset_options_are_reused_by_value_only():
    env = gym.make("SPMDamper-v1")
    b = env.unwrapped._batch
    sea = {"kind": "jonswap", "hs": [0.004, 0.02], "tp": 0.6, "gamma": 3.0}
    first = b.options({"sea": sea, "initial_pitch": 0.01})
    assert b.options({"initial_pitch": 0.01, "sea": dict(sea)}) is first
    assert b.options({"sea": sea, "initial_pitch": 0.02}) is not first
    assert b.options({"sea": {**sea, "hs": (0.004, 0.02)}, "initial_pitch": 0.01}) == first
    sea["tp"] = 0.7  # the same dict, changed: checked again
    assert b.options({"sea": sea, "initial_pitch": 0.01}).sea != first.sea
    with pytest.raises(ValueError, match="unknown reset option"):
        b.options({"sea": sea, "bogus": 1})
    with pytest.raises(ValueError):  # a bad value is rejected every time, never cached
        b.options({"initial_pitch": float("nan")})
    with pytest.raises(ValueError):
        b.options({"initial_pitch": float("nan")})
    # the episode drawn with reused options is that of options checked afresh
    b._checked.clear()
    regular = {"sea": {"kind": "regular", "omega_ratio": [1.9, 2.1], "amplitude": 0.004}}
    a = env.reset(seed=3, options=regular)  # checked now
    assert len(b._checked) == 1
    c = env.reset(seed=3, options=regular)  # reused
    _same(a[0], c[0])
    assert a[1] == c[1]
