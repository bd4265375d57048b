"""Resets of many members as array work: equal to the per-member (scalar) path, bit for bit.

The reference here is the library's scalar path member by member: `SeaSampler.sample`,
`SeaState.components`, `FloaterConfig.with_pretension`, `FloaterModel.mode_state` and
`params_for`, `excitation_coefficients`; the batch must give the same draws and values.
"""

import numpy as np
import pytest

from tether_env.config.floater import DRAFT_TOLERANCE, load_floater
from tether_env.envs.core import FloaterBatch
from tether_env.envs.settings import EnvSettings
from tether_env.errors import ConfigError, WaveError
from tether_env.waves import dispersion, limits, spectra, synthesis
from tether_env.waves.excitation import excitation_coefficients
from tether_env.waves.sampling import Choice, ScatterTable, SeaStateConfig, Uniform

SEAS = {
    "default": None,
    "regular": {"kind": "regular", "omega_ratio": [1.8, 2.2], "amplitude": [0.001, 0.01]},
    "jonswap": {"kind": "jonswap", "hs": [0.004, 0.02], "tp": [0.5, 0.8], "gamma": [1, 7]},
    "pm": {"kind": "pm", "hs": [0.004, 0.02], "tp": [0.5, 0.8]},
    "mixture": {"kind": "mixture", "weights": [1, 2, 1],
                "seas": [{"kind": "pm", "hs": 0.006, "tp": 0.6},
                         {"kind": "regular", "omega": 10.0, "amplitude": 0.002},
                         {"kind": "jonswap", "hs": 0.01, "tp": [0.5, 0.7]}]},
}
OPTIONS = [None, {"pretension_fraction": 0.9}, {"initial_pitch": 0.02},
           {"pretension": 1.4, "sea": {"kind": "pm", "hs": 0.01, "tp": 0.6}}]


def _reference(b: FloaterBatch, rng, opts):
    """One member's episode by the scalar path, in the documented draw order."""
    s = b.settings
    sea = (opts.sea or b.sea).sample(rng)
    comps = sea.components(rng, s.n_components) if sea.kind == "irregular" else \
        sea.components(rng)
    nominal = b.cfg.tether.pretension
    if opts.pretension is not None:
        pretension = opts.pretension
    elif opts.pretension_fraction is not None:
        pretension = opts.pretension_fraction * nominal
    elif s.pretension is not None:
        pretension = s.pretension
    else:
        pretension = rng.uniform(*s.pretension_range) * nominal
    variant = b.cfg.with_pretension(pretension)
    pitch = opts.initial_pitch if opts.initial_pitch is not None else \
        s.initial_pitch * rng.standard_normal()
    return sea, comps, variant, pitch


def _check_against_reference(b: FloaterBatch, seeds, opts):
    refs = [_reference(b, np.random.default_rng(k), o) for k, o in zip(seeds, opts, strict=True)]
    for i, (sea, comps, variant, pitch) in enumerate(refs):
        assert b.sea_states[i] == sea
        mine = b.components[i]
        for name in ("omega", "amplitude", "phase", "wavenumber"):
            np.testing.assert_array_equal(getattr(mine, name), getattr(comps, name))
        assert mine.depth == comps.depth
        n, a = comps.n, b._sea
        assert a.sizes[i] == n
        np.testing.assert_array_equal(a.omega[i, :n], comps.omega)
        np.testing.assert_array_equal(a.phase[i, :n], comps.phase)
        np.testing.assert_array_equal(a.amplitude[i, 0, :n], comps.amplitude)
        coeffs = excitation_coefficients(comps, b.db)
        np.testing.assert_array_equal(a.c_re[i, :, :n], coeffs.real.T)
        np.testing.assert_array_equal(a.c_im[i, :, :n], coeffs.imag.T)
        np.testing.assert_array_equal(b.sim.y[i], b.model.mode_state(pitch, variant))
        np.testing.assert_array_equal(b.sim.params[i], b.model.params_for(variant))
        assert b.pretension[i] == variant.tether.pretension


@pytest.mark.filterwarnings("ignore:.*outside the hydro database")  # TLSPAR's band
@pytest.mark.parametrize("floater", ["spm", "tlspar"])
@pytest.mark.parametrize("sea", list(SEAS))
def test_batched_reset_equals_the_scalar_path_member_by_member(floater, sea):
    b = FloaterBatch(EnvSettings(floater=floater, sea=SEAS[sea], n_components=60), 12)
    seeds = list(range(40, 52))
    opts = [b.options(OPTIONS[k % len(OPTIONS)] if sea == "default" else None)
            for k in range(12)]
    b.reset_many(range(12), [np.random.default_rng(k) for k in seeds], opts)
    _check_against_reference(b, seeds, opts)


@pytest.mark.parametrize("settings", [{"tether": "lumped"}, {"pretension": 1.45},
                                      {"control": "damper_tensioner", "floater": "tlspar"}])
def test_batched_reset_equals_the_scalar_path_for_other_settings(settings):
    b = FloaterBatch(EnvSettings(n_components=30, episode_duration=5.0, **settings), 6)
    opts = [b.options(None)] * 6
    b.reset_many(range(6), [np.random.default_rng(k) for k in range(6)], opts)
    _check_against_reference(b, range(6), opts)


def _state(b):
    return [b.sim.y.copy(), b.sim.params.copy(), b.sim.tables.copy(), b._eta.copy(),
            b._sea.omega.copy(), b._sea.c_re.copy(), b.pretension.copy(),
            b.tracker.sections.copy()]


@pytest.mark.filterwarnings("ignore:.*outside the hydro database")
@pytest.mark.parametrize("floater", ["spm", "tlspar"])
def test_one_member_reset_equals_that_member_in_a_batch_reset(floater):
    kw = {"floater": floater, "sea": SEAS["mixture"], "episode_duration": 20.0}
    a, b = FloaterBatch(EnvSettings(**kw), 5), FloaterBatch(EnvSettings(**kw), 5)
    opts = [a.options(o) for o in (OPTIONS + [None])[:5]]
    a.reset_many(range(5), [np.random.default_rng(k) for k in range(5)], opts)
    for k in range(5):
        b.reset(k, np.random.default_rng(k), opts[k])
    for x, y in zip(_state(a), _state(b), strict=True):
        np.testing.assert_array_equal(x, y)
    assert a.sea_states == b.sea_states


def test_a_generator_shared_by_members_draws_member_after_member():
    a, b = FloaterBatch(EnvSettings(), 3), FloaterBatch(EnvSettings(), 3)
    ra, rb = np.random.default_rng(3), np.random.default_rng(3)
    a.reset_many([0, 1, 2], [ra, ra, ra], [a.options(None)] * 3)
    for i in range(3):
        b.reset(i, rb, b.options(None))
    for x, y in zip(_state(a), _state(b), strict=True):
        np.testing.assert_array_equal(x, y)
    assert ra.random() == rb.random()


@pytest.mark.parametrize("settings", [
    {"floater": "spm", "control": "damper", "obs_noise": {"pitch": 0.002, "tension": 0.01},
     "obs_latency": 2},
    {"floater": "tlspar", "control": "tensioner"},
    {"floater": "tlspar", "control": "damper_tensioner", "obs_latency": 1},
])
def test_seeded_runs_with_autoresets_equal_those_reset_member_by_member(settings):
    """Batch resets (and batch autoresets) against one reset per member: the same
    observations, rewards and ends over 200 steps with random actions."""
    n = 6
    runs = []
    for batched in (True, False):
        b = FloaterBatch(EnvSettings(episode_duration=20.0, **settings), n)
        b.set_horizon(70)
        rngs = [np.random.default_rng(100 + k) for k in range(n)]
        noise, acts = np.random.default_rng(1), np.random.default_rng(2)

        def reset(idx, b=b, rngs=rngs, batched=batched):
            if batched:
                b.reset_many(idx, [rngs[i] for i in idx], [b.options(None)] * len(idx))
            else:
                for i in idx:
                    b.reset(i, rngs[i], b.options(None))

        reset(list(range(n)))
        b.sensors.prime(np.arange(n), b.observe(noise))
        out = []
        for _ in range(200):
            rewards, _, terminated, truncated = b.step(acts.uniform(-1, 1, (n, b.action_dim)))
            done = np.flatnonzero(terminated | truncated)
            if done.size:
                reset(list(done))
            obs = b.sensors.push(b.observe(noise))
            out.append((obs.copy(), rewards.copy(), terminated.copy(), truncated.copy()))
        runs.append(out)
    for x, y in zip(*runs, strict=True):
        for u, v in zip(x, y, strict=True):
            np.testing.assert_array_equal(u, v)


def test_sample_many_equals_sample_each_with_resampling_clipping_and_choices():
    shallow = 0.3  # m: part of the ranges breaks, so some members redraw
    configs = [
        SeaStateConfig(kind=Choice(("regular", "irregular"), (1, 3)), hs=(0.01, 0.09),
                       tp=(0.4, 0.9), amplitude=(0.005, 0.03), pitch_frequency=5.0,
                       depth=shallow),
        SeaStateConfig(spectrum=Choice(("jonswap", "pm", "bretschneider")), hs=(0.01, 0.1),
                       tp=(0.3, 0.6), gamma=Uniform(1.0, 6.0), on_breaking="clip"),
        SeaStateConfig(scatter=ScatterTable((0.0, 0.02, 0.05), (0.4, 0.6, 0.9),
                                            ((1, 2), (3, 0)))),
    ]
    for config in configs:
        many = config.sample_many([np.random.default_rng(k) for k in range(60)])
        assert many == [config.sample(np.random.default_rng(k)) for k in range(60)]
    redrawn = configs[0]
    assert any(redrawn.sample(np.random.default_rng(k)) != redrawn._draw(
        np.random.default_rng(k)) for k in range(60))  # the case exercises redraws


def test_sample_many_raises_as_sample_when_every_draw_breaks():
    config = SeaStateConfig(kind="regular", amplitude=(0.2, 0.3), omega_ratio=(1.9, 2.0),
                            pitch_frequency=5.0, depth=0.4, max_tries=3)
    with pytest.raises(WaveError, match="no sea state within the breaking limit"):
        config.sample_many([np.random.default_rng(0)])


@pytest.mark.parametrize("depth", [None, 0.3, 5.0])
def test_elementwise_wavenumbers_and_breaking_ratios_equal_one_call_each(depth):
    omega = np.concatenate([np.geomspace(0.05, 40.0, 50), [0.0]])
    each = dispersion.wavenumber_each(omega, depth)
    np.testing.assert_array_equal(each, [dispersion.wavenumber(w, depth) for w in omega])
    regular = np.arange(50) % 2 == 0
    height, freq = np.linspace(0.001, 0.1, 50), np.geomspace(0.2, 30.0, 50)
    ratios = limits.breaking_ratios(regular, height, freq, depth)
    for r, h, f, got in zip(regular, height, freq, ratios, strict=True):
        sea = spectra.RegularWave(h, f) if r else spectra.PiersonMoskowitz(h, f)
        assert got == limits.breaking_ratio(sea, depth)


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_installations_equal_with_pretension_and_keep_its_errors(name):
    cfg = load_floater(name)
    t0 = cfg.tether.pretension
    p = t0 * np.linspace(0.85, 1.15, 7)
    inst = cfg.installations(p)
    for q, value in enumerate(p):
        v = cfg.with_pretension(float(value))
        assert (inst.draft[q], inst.length[q], inst.buoyancy[q], inst.gm0[q],
                inst.waterplane_area[q]) == (v.draft, v.tether.length, v.buoyancy, v.gm0,
                                             v.waterplane_area)
    shift = DRAFT_TOLERANCE * cfg.draft * cfg.rho * cfg.g * cfg.waterplane_area
    for bad in (-1.0, 0.0, t0 + 1.5 * shift, float("nan")):
        with pytest.raises(ConfigError) as expected:
            cfg.with_pretension(bad)
        with pytest.raises(ConfigError, match="pretension") as got:
            cfg.installations([t0, bad])
        assert str(got.value) == str(expected.value)


def test_spectrum_batch_shapes_equal_each_spectrum_and_bands_the_fine_grid_band():
    family = [spectra.Jonswap(0.01 * (k + 1), 0.5 + 0.05 * k, 1.0 + 2.0 * k) for k in range(6)]
    batch = spectra.SpectrumBatch.of(family)
    omega = np.linspace(1.0, 60.0, 300)[None, :] * np.ones((6, 1))
    for row, sp in zip(batch.shape(omega), family, strict=True):
        np.testing.assert_array_equal(row, sp.shape(omega[0]))
    lo, hi = synthesis.spectral_bands(batch)
    for sp, low, high in zip(family, lo, hi, strict=True):
        assert synthesis.spectral_band(sp) == (low, high)
        w = np.linspace(*sp.support(), 8192)  # the same grid in omega: the band moves
        cum = np.concatenate([[0.0], np.cumsum(np.diff(w) * (sp.shape(w)[1:]  # by round-off
                                                              + sp.shape(w)[:-1]) / 2)])
        cum /= cum[-1]
        ref = np.interp([0.25 * 2e-3, 1 - 0.75 * 2e-3], cum, w)
        np.testing.assert_allclose([low, high], ref, rtol=1e-11)
    with pytest.raises(WaveError, match="one family"):
        spectra.SpectrumBatch.of([family[0], spectra.PiersonMoskowitz(0.01, 0.6)])


def test_morison_members_get_the_tables_of_their_scalar_seas(tmp_path):
    """Hull strips (Morison drag) take whole-episode tables member by member from the
    components the batch synthesised."""
    from tether_env.config.floater import BUILTIN_DIR
    from tether_env.dynamics.forcing import wave_forcing
    from tether_env.envs.core import TABLE_DT

    text = (BUILTIN_DIR / "spm.yaml").read_text().replace("model: linear", "model: morison")
    path = tmp_path / "spm_morison.yaml"
    path.write_text(text)
    b = FloaterBatch(EnvSettings(floater=str(path), episode_duration=3.0, n_components=20), 3)
    opts = [b.options(None)] * 3
    b.reset_many(range(3), [np.random.default_rng(k) for k in range(3)], opts)
    _check_against_reference(b, range(3), opts)
    for k in range(3):
        comps = _reference(b, np.random.default_rng(k), opts[k])[1]
        forcing = wave_forcing(b.model, b.db, comps, b.horizon * b.settings.control_dt,
                               b.settings.ramp, TABLE_DT, elevation=False)
        np.testing.assert_array_equal(b.sim.tables[k, :len(forcing.excitation)],
                                      forcing.excitation)
