"""The lumped-mass line on its own, driven by an imposed keel-pin motion.

Used to cross-check the line model against MoorDyn (the same line, the same imposed motion)
and to time it. The keel pin moves as
    keel(t) = rest + r(t) (amp_x sin(omega t), amp_z sin(omega t)),
r(t) a half-cosine ramp over `ramp` s; the anchor stays at the origin.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics import layout as L
from tether_env.dynamics.kernel import line_rhs
from tether_env.dynamics.model import _param_row, line_statics, lumped_dt


@njit(cache=True)
def _keel(t, l1, omega, ax, az, ramp):
    """Keel pin position and velocity (m, m/s) at time t (s)."""
    if t < ramp:
        r = 0.5 * (1.0 - math.cos(math.pi * t / ramp))
        rd = 0.5 * math.pi / ramp * math.sin(math.pi * t / ramp)
    else:
        r, rd = 1.0, 0.0
    s, c = math.sin(omega * t), math.cos(omega * t)
    return (r * ax * s, l1 + r * az * s, rd * ax * s + r * ax * omega * c,
            rd * az * s + r * az * omega * c)


@njit(cache=True)
def _integrate(y, p, l1, omega, ax, az, ramp, dt, n_steps, every, out):
    n_free = y.shape[0] // 4
    k1 = np.zeros_like(y)
    k2 = np.zeros_like(y)
    k3 = np.zeros_like(y)
    k4 = np.zeros_like(y)
    tmp = np.empty_like(y)
    t = 0.0
    for n in range(n_steps):
        kx, kz, kvx, kvz = _keel(t, l1, omega, ax, az, ramp)
        fx, fz, ta = line_rhs(y, 0, n_free, p, 0.0, 0.0, 0.0, 0.0, kx, kz, kvx, kvz,
                              0.0, 0.0, k1)
        if n % every == 0 and n // every < out.shape[0]:
            out[n // every, 0] = t
            out[n // every, 1] = ta
            out[n // every, 2] = math.sqrt(fx * fx + fz * fz)
        kx, kz, kvx, kvz = _keel(t + 0.5 * dt, l1, omega, ax, az, ramp)
        for i in range(y.shape[0]):
            tmp[i] = y[i] + 0.5 * dt * k1[i]
        line_rhs(tmp, 0, n_free, p, 0.0, 0.0, 0.0, 0.0, kx, kz, kvx, kvz, 0.0, 0.0, k2)
        for i in range(y.shape[0]):
            tmp[i] = y[i] + 0.5 * dt * k2[i]
        line_rhs(tmp, 0, n_free, p, 0.0, 0.0, 0.0, 0.0, kx, kz, kvx, kvz, 0.0, 0.0, k3)
        kx, kz, kvx, kvz = _keel(t + dt, l1, omega, ax, az, ramp)
        for i in range(y.shape[0]):
            tmp[i] = y[i] + dt * k3[i]
        line_rhs(tmp, 0, n_free, p, 0.0, 0.0, 0.0, 0.0, kx, kz, kvx, kvz, 0.0, 0.0, k4)
        for i in range(y.shape[0]):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        t += dt


def simulate_imposed_line(cfg: FloaterConfig, omega: float, amp_x: float, amp_z: float,
                          duration: float, ramp: float = 5.0, dt: float | None = None,
                          record_dt: float = 0.001) -> dict:
    """Tension at the anchor and at the keel (N) of the lumped line under imposed motion."""
    p = _param_row(cfg, np.eye(3), np.zeros((3, 3)), 1e-3)
    st = line_statics(cfg)
    y = np.zeros(4 * (cfg.tether.segments - 1))
    y[1::4] = st["node_heights"]
    dt = dt or lumped_dt(cfg)
    n_steps = int(round(duration / dt))
    every = max(1, int(round(record_dt / dt)))
    out = np.full((n_steps // every, 3), np.nan)
    start = time.perf_counter()
    _integrate(y, p, cfg.tether.length, omega, amp_x, amp_z, ramp, dt, n_steps, every, out)
    wall = time.perf_counter() - start
    return {"t": out[:, 0], "tension_anchor": out[:, 1], "tension_keel": out[:, 2],
            "wall_time": wall, "dt": dt, "segments": cfg.tether.segments,
            "static_anchor_tension": float(st["tensions"][0]), "layout": L.N_PARAM}
