"""Wind on the floater's windage (tether_env.dynamics.loads, `tether-env regular --wind`):
Kaimal gusts with their variance, mean offsets from the thrust and tether-pendulum balance
(issue 15 item 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from tests.statics import pendulum_offsets
from tether_env.config.floater import load_floater
from tether_env.dynamics.loads import RHO_AIR, Wind, gust_series, kaimal_spectrum, wind_loads
from tether_env.errors import ConfigError
from tether_env.experiments.regular import RegularCase, run_regular

CALM = RegularCase(6.0, 0.001)


@pytest.mark.parametrize("speed, sigma, length", [(1.14, 0.114, 3.402), (11.4, 2.0, 340.2)])
def test_the_kaimal_spectrum_integrates_to_its_variance(speed, sigma, length):
    total, _ = quad(lambda f: kaimal_spectrum(f, speed, sigma, length), 0.0, np.inf,
                    limit=200)
    assert total == pytest.approx(sigma ** 2, rel=1e-6)


def test_a_gust_record_has_the_spectrum_on_its_grid_and_its_variance():
    wind, length, n, dt = Wind(1.14, 0.15, seed=3), 3.402, 2 ** 15, 0.01
    v = gust_series(wind, length, n, dt)
    f = np.fft.rfftfreq(n, dt)[1:-1]
    s = kaimal_spectrum(f, wind.speed, 0.15 * 1.14, length)
    amplitudes = 2.0 * np.abs(np.fft.rfft(v))[1:-1] / n
    np.testing.assert_allclose(amplitudes, np.sqrt(2.0 * s * f[0]), rtol=1e-9)
    assert v.var() == pytest.approx(np.sum(s) * f[0], rel=1e-3)
    # the grid (1/327.68 s to 50 Hz) holds nearly all of sigma^2
    assert v.var() == pytest.approx((0.15 * 1.14) ** 2, rel=0.05)
    assert abs(v.mean()) < 1e-12
    other = gust_series(Wind(1.14, 0.15, seed=4), length, n, dt)
    assert abs(np.corrcoef(v, other)[0, 1]) < 0.1


def test_the_loads_are_the_drag_and_thrust_of_the_windage():
    cfg = load_floater("tlspar")
    w = cfg.windage
    loads = wind_loads(cfg, Wind(-0.8), 4, 0.01)
    q = -0.5 * RHO_AIR * 0.64
    disc = w.thrust_coefficient * math.pi / 4 * w.rotor_diameter ** 2
    np.testing.assert_allclose(loads[:, 0], q * (w.drag_coefficient * w.area + disc),
                               rtol=1e-12)
    np.testing.assert_allclose(loads[:, 2], q * (w.drag_coefficient * w.area * (
        w.height - cfg.cog_height) + disc * (w.hub_height - cfg.cog_height)), rtol=1e-12)
    assert np.all(loads[:, 1] == 0.0)


def _balance(cfg, speed, intensity):
    """Small-angle statics under the mean of 1/2 rho_a C A V|V| (gusts add I^2 V^2)."""
    w = cfg.windage
    q = 0.5 * RHO_AIR * speed * abs(speed) * (1.0 + intensity ** 2)
    disc = w.thrust_coefficient * math.pi / 4 * w.rotor_diameter ** 2
    force = q * (w.drag_coefficient * w.area + disc)
    moment = q * (w.drag_coefficient * w.area * (w.height - cfg.cog_height)
                  + disc * (w.hub_height - cfg.cog_height))
    return pendulum_offsets(cfg, force, moment)


@pytest.mark.parametrize("floater, speed, intensity", [("tlspar", 0.4, 0.0),
                                                       ("tlspar", -0.4, 0.1),
                                                       ("spm", 3.0, 0.1)])
def test_the_mean_offsets_follow_the_thrust_and_pendulum_balance(floater, speed, intensity):
    cfg = load_floater(floater)
    (res,) = run_regular(cfg, [CALM], duration=200.0, ramp=5.0,
                         wind=Wind(speed, intensity, seed=1))
    angle, pitch, surge = _balance(cfg, speed, intensity)
    ch = res.channels
    assert ch["tether_angle"]["mean"] == pytest.approx(angle, rel=0.10)
    assert ch["pitch"]["mean"] == pytest.approx(pitch, rel=0.10)
    assert ch["surge"]["mean"] == pytest.approx(surge, rel=0.10)


@pytest.mark.parametrize("speed, intensity", [(math.nan, 0.1), (101.0, 0.0), (1.0, 1.5),
                                              (1.0, -0.1)])
def test_a_bad_wind_is_refused(speed, intensity):
    with pytest.raises(ConfigError, match="wind"):
        Wind(speed, intensity)
