"""Free-decay test: release from rest in the pitch mode shape (design.md, "Decay runs")."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tether_env.analysis.harmonics import Decay, decay_analysis
from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.budget import check_duration, check_run
from tether_env.dynamics.damping import morison_equivalent_ratio
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import BatchSimulator, Events
from tether_env.errors import SimulationError

RECORD_DT = 0.002  # s


@dataclass
class DecayResult:
    """Frequency and damping of the pitch-mode decay, with the record."""

    decay: Decay
    initial_pitch: float  # rad
    linear_frequency: float  # rad/s, undamped coupled linear pitch mode of the model
    morison_equivalent_ratio: float | None  # pitch-mode ratio of the hull drag at `pitch`
    events: Events
    time: np.ndarray = field(repr=False)
    series: np.ndarray = field(repr=False)  # (n_t, 5)


def run_decay(cfg: FloaterConfig, pitch: float = 0.05, duration: float = 30.0,
              tether: str = "elastic", ablation: str = "full",
              model: FloaterModel | None = None, dt: float | None = None) -> DecayResult:
    """Release from theta2 = `pitch` rad, theta1 = lambda theta2, and analyse the decay."""
    check_duration(duration)
    model = model or build_model(cfg, tether=tether, ablation=ablation, dt=dt)
    n_steps = max(1, check_run(duration, model.dt, 1, RECORD_DT))
    sim = BatchSimulator(model, 1)
    sim.reset([0], state=model.mode_state(pitch, cfg), params=model.params_for(cfg))
    every = max(1, int(round(RECORD_DT / model.dt)))
    rec = sim.advance(n_steps, record_every=every)[0]
    events = sim.events_of(0)
    if events.diverged:
        raise SimulationError("the decay run diverged (non-finite state or capsize)")
    t = np.arange(rec.shape[0]) * every * model.dt
    eq = morison_equivalent_ratio(model, pitch) if model.n_strips else None
    return DecayResult(decay_analysis(t, rec[:, 0]), pitch, model.pitch_frequency, eq, events,
                       t, rec)
