"""Detuning's offset ranking on synthetic tongue tables, its wave estimates on synthetic
signals, and the held-out TLSPAR cell where paying out would slack the line."""

import math

import numpy as np
import pytest

from agents import load_policy
from agents.baselines import (
    DWELL,
    DWELL_CROSSED,
    GROWTH,
    HOLD,
    IRREGULAR_LIMIT,
    OFFSETS,
    SLACK_TOLERANCE,
    Passive,
    TongueTable,
    detuning_offset,
    plant,
)
from agents.benchmark import run_episodes
from tether_env.envs.settings import OBSERVATIONS, EnvSettings

CH = {c: i for i, c in enumerate(OBSERVATIONS)}
HALF = OFFSETS // 2
STROKES = np.arange(-HALF, HALF + 1) * 0.01 / HALF  # m: offset j sits at grid row i - j


def _table(critical_by_row, slack_by_row, distance_by_row=None) -> TongueTable:
    """A one-frequency table over 13 unit-spaced tensions with the given per-row values."""
    m = len(critical_by_row)
    col = np.ones((m, 1))
    distance = col * 0.1 if distance_by_row is None else np.asarray(distance_by_row)[:, None]
    return TongueTable(tensions=np.arange(m, dtype=float) + 1.0, omegas=np.array([5.0]),
                       critical=np.asarray(critical_by_row, float)[:, None] * col,
                       slack=np.asarray(slack_by_row, float)[:, None] * col,
                       distance=distance, strokes=STROKES)


def _choice(table, pretension, amplitude, held=np.nan, current=0.0):
    stroke, inside = detuning_offset(table, np.array([5.0]), np.array([pretension]),
                                     np.array([amplitude]), np.array([held]),
                                     np.array([current]))
    return float(stroke[0]), bool(inside[0])


def _pick(table, pretension, amplitude, held=np.nan, current=0.0):
    return _choice(table, pretension, amplitude, held, current)[0]


def test_from_inside_the_tongue_the_largest_critical_amplitude_among_taut_offsets_wins():
    """Installed at row 6 (tension 7), stroke 0, inside the tongue (a_c 1 below the 1.5 m
    wave): offsets j reach rows 9 ... 3. With every line taut the largest a_c wins; once
    the wave slacks the line at rows 6 and below, the best of rows 7-9."""
    critical = [1, 1, 1, 2, 3, 4, 1, 2, 2.5, 9, 5, 1, 1]
    slack = [2.0] * 13
    assert _choice(_table(critical, slack), 7.0, 1.5) == (pytest.approx(STROKES[0]), True)
    critical[9] = 0.5  # row 9 now in the tongue: row 5 (offset +1, a_c 4) is the best
    assert _pick(_table(critical, slack), 7.0, 1.5) == pytest.approx(STROKES[HALF + 1])
    slack = [0.25 * r for r in range(13)]  # a_s grows with tension: 1.5 m at the install
    # a 1.6 m wave slacks rows 6 and below: of rows 7-9 (a_c 2, 2.5, 0.5) row 8 wins
    assert _pick(_table(critical, slack), 7.0, 1.6) == pytest.approx(STROKES[HALF - 2])


def test_when_every_offset_slacks_the_line_the_tautest_wins():
    critical = [5.0] * 13
    slack = [0.1 * r for r in range(13)]
    # a 2 m wave slacks every row: the highest tension reachable (row 9, offset -3) is chosen
    assert _choice(_table(critical, slack), 7.0, 2.0) == (pytest.approx(STROKES[0]), True)


def test_from_a_stable_stroke_the_way_through_the_tongue_counts():
    """Rows 3 ... 9 have a_c 4, 3, 1, 0.2, 1, 3, 9 (the tongue's centre at row 6). At the
    stroke +s_max (row 3, a_c 4 above the 2 m wave) the offset -s_max (row 9, a_c 9) is
    only reached through the centre, a_c 0.2 on the way: the stroke stays. From inside the
    tongue (stroke 0, row 6) every way out passes a larger a_c: row 9 wins."""
    critical = [1, 1, 1, 4, 3, 1, 0.2, 1, 3, 9, 1, 1, 1]
    table = _table(critical, [5.0] * 13)
    top = STROKES[-1]
    assert _choice(table, 7.0, 2.0, current=top) == (pytest.approx(top), False)
    assert _choice(table, 7.0, 2.0, current=0.0) == (pytest.approx(STROKES[0]), True)


def test_ties_in_critical_amplitude_go_to_the_farthest_from_the_tongue_centre():
    critical = [np.inf] * 13  # all stable
    distance = [0.1] * 13
    distance[4] = 0.3  # row 4: offset +2 from row 6
    assert _pick(_table(critical, [1.0] * 13, distance), 7.0, 0.1) == \
        pytest.approx(STROKES[HALF + 2])


def test_offsets_off_the_grid_are_never_chosen():
    critical = [1.0] * 13
    critical[0] = 0.1
    critical[2] = 9.0
    # installed at row 0 (inside: a_c 0.1 below the wave): only offsets j <= 0 (rows 0-3)
    # exist; row 2 (offset -2) wins
    assert _pick(_table(critical, [1.0] * 13), 1.0, 0.5) == pytest.approx(STROKES[HALF - 2])


def test_the_held_target_survives_a_pretension_jitter_across_a_row_boundary():
    """Row 7 has the best a_c (5.0), row 8 nearly as good (4.8), the stroke at 0. T_hat
    jittering across the boundary of rows 6 and 7 (tensions 7 and 8 N) flips the unheld
    choice between offset -1 (row 6 + 1) and 0; the held offset -1 stays (from row 7 it
    reaches row 8, a_c at least HOLD x the best's, line taut) and lets go once row 8 is
    clearly worse or slacks."""
    critical = [1.0] * 13
    critical[7], critical[8] = 5.0, 4.8
    assert 4.8 >= HOLD * 5.0 > 4.0  # the premise of the cases below
    table = _table(critical, [1.0] * 13)
    minus, zero = STROKES[HALF - 1], STROKES[HALF]
    assert _pick(table, 7.3, 0.1) == pytest.approx(minus)
    assert _pick(table, 7.7, 0.1) == pytest.approx(zero)
    held = minus
    for t in 7.5 + np.random.default_rng(0).uniform(-0.3, 0.3, 50):
        held = _pick(table, t, 0.1, held)
        assert held == pytest.approx(minus)
    critical[8] = 4.0
    assert _pick(_table(critical, [1.0] * 13), 7.7, 0.1, minus) == pytest.approx(zero)
    critical[8] = 4.8
    slack = [1.0] * 13
    slack[8] = 0.05  # a 0.1 m wave slacks row 8
    assert _pick(_table(critical, slack), 7.7, 0.1, minus) == pytest.approx(zero)


@pytest.mark.parametrize("ratio", [1.9, 2.1])
def test_the_wave_estimates_of_a_regular_wave(ratio):
    """A regular elevation a sin(w t) (channels eta / r_wl, eta' / (r_wl w1)) behind a 10 s
    ramp: after the ramp w_hat is w and a_hat is a (the envelope's peak), each to 1 %."""
    law = load_policy("TLSPARTensioner-v1/detuning")
    p = plant("tlspar")
    w, a = ratio * p.w1, 0.07
    law.reset(1)
    for k in range(1, 801):
        t = k * law.control_dt
        ramp = 0.5 * (1 - math.cos(math.pi * min(t, 10.0) / 10.0))
        ch = {"elevation": np.array([ramp * a * math.sin(w * t) / p.r_wl]),
              "elevation_rate": np.array([ramp * a * w * math.cos(w * t) / (p.r_wl * p.w1)])}
        w_hat = law.wave_frequency(ch)
        a_hat = law.wave_amplitude(ch, w_hat)
    assert w_hat[0] == pytest.approx(w, rel=0.01)
    assert a_hat[0] == pytest.approx(a, rel=0.01)


def test_detuning_keeps_the_tlspar_line_taut_at_9cm_above_the_tongue():
    """TLSPAR at 2.08 w1, 9 cm, nominal pretension, seeds outside every suite: the linear
    map's largest a_c lies paying out, where this wave slacks the line; the policy pulls
    in instead and removes the issue's 80 % of the passive sub-harmonic."""
    p = plant("tlspar")
    settings = EnvSettings(floater="tlspar", control="tensioner", episode_duration=90.0)
    seeds = [777, 778]
    options = [{"sea": {"kind": "regular", "omega": 2.08 * p.w1, "amplitude": 0.09},
                "pretension_fraction": 1.0, "initial_pitch": x} for x in (0.008, -0.012)]
    passive, _ = run_episodes(Passive(env_id="TLSPARTensioner-v1"), settings, seeds, 0.25,
                              options=options)
    law = load_policy("TLSPARTensioner-v1/detuning")
    rows, _ = run_episodes(law, settings, seeds, 0.25, options=options)
    for ref, row in zip(passive, rows, strict=True):
        assert ref["subharmonic_pitch"] > 0.02  # the passive floater is in the tongue
        assert row["termination"] == "time_limit"
        assert row["subharmonic_pitch"] < 0.2 * ref["subharmonic_pitch"]
        assert row["max_tension"] <= ref["max_tension"] * 1.05  # no snap loads


def test_the_table_is_interpolated_in_wave_frequency():
    """Two frequency columns (4 and 6 rad/s) whose best rows swap: between them a_c is
    linear in w, so the choice follows the nearer column's best; a stable (infinite) a_c
    next to a finite one counts as the finite one. The stroke is at 0, inside the tongue
    (a_c 1 below the 1.5 m wave), so each target's own a_c counts."""
    m = 13
    critical = np.ones((m, 2))
    critical[9] = (9.0, 1.0)  # offset -3 from row 6
    critical[3] = (1.0, 9.0)  # offset +3
    table = TongueTable(tensions=np.arange(m, dtype=float) + 1.0, omegas=np.array([4.0, 6.0]),
                        critical=critical, slack=np.full((m, 2), 5.0),
                        distance=np.full((m, 2), 0.1), strokes=STROKES)

    def pick(w):
        stroke, _ = detuning_offset(table, np.array([w]), np.array([7.0]), np.array([1.5]))
        return float(stroke[0])

    assert pick(4.5) == pytest.approx(STROKES[0])  # row 9: 7.0 against row 3: 3.0
    assert pick(5.5) == pytest.approx(STROKES[-1])
    critical[9] = (np.inf, 1.0)  # stable at 4 rad/s, 1 m at 6: 1 m between them
    critical[3] = (2.0, 2.0)
    assert pick(4.5) == pytest.approx(STROKES[-1])
    assert pick(4.0) == pytest.approx(STROKES[0])  # on the column itself: stable


def _run_safeguard(growth_rate: float) -> tuple:
    """Drive the TLSPAR law with a regular wave at 2.1 w1 (7 cm, no ramp) and a synthetic
    pitch at w / 2 whose amplitude starts at 0.012 rad and changes at `growth_rate` (1/s)
    for 40 s. Returns (the first target's offset index, failed flags, final target m)."""
    law = load_policy("TLSPARTensioner-v1/detuning")
    p = plant("tlspar")
    w, a, dt = 2.1 * p.w1, 0.07, law.control_dt
    v = 0.5 * w
    law.reset(1)
    first = None
    for k in range(1, 801):
        t = k * dt
        s = 0.012 * math.exp(growth_rate * t)
        ch = {"elevation": np.array([a * math.sin(w * t) / p.r_wl]),
              "elevation_rate": np.array([a * w * math.cos(w * t) / (p.r_wl * p.w1)]),
              "pitch": np.array([s * math.sin(v * t) / law.pitch_scale]),
              "pitch_rate": np.array([s * v * math.cos(v * t) / (law.pitch_scale * p.w1)]),
              "tension": np.array([0.0]), "stroke": law._memory["stroke"].copy()
              if law._memory and "stroke" in law._memory else np.array([0.0])}
        law.command(ch, 1)
        if first is None and k * dt > 5.0:
            first = int(np.abs(law.table.strokes - law._memory["target"][0]).argmin())
    return first, law._memory["failed"][0] > 0, float(law._memory["target"][0])


def test_a_growing_subharmonic_makes_detuning_leave_its_offset_and_a_decaying_one_not():
    """With a sub-harmonic growing at 0.05 /s (doubling in 14 s) the offset held first is
    marked failed and the target moves elsewhere; decaying at 0.05 /s nothing fails and the
    first target stays."""
    first, failed, target = _run_safeguard(+0.05)
    assert failed[first]
    assert abs(target - plant("tlspar").s_max * (first - HALF) / HALF) > 1e-9
    first, failed, target = _run_safeguard(-0.05)
    assert not failed.any()
    assert target == pytest.approx(plant("tlspar").s_max * (first - HALF) / HALF)


def test_failed_offsets_rank_below_every_taut_offset():
    """The table's best offset (row 9, a_c 9) once failed loses to the next best (row 5,
    offset +1, a_c 4), and a held target that failed is let go."""
    critical = [1, 1, 1, 2, 3, 4, 1, 2, 2.5, 9, 5, 1, 1]
    table = _table(critical, [2.0] * 13)
    failed = np.zeros((1, OFFSETS), bool)
    failed[0, 0] = True
    stroke, inside = detuning_offset(table, np.array([5.0]), np.array([7.0]), np.array([1.5]),
                                     np.array([STROKES[0]]), np.array([STROKES[0]]), failed)
    assert stroke[0] == pytest.approx(STROKES[HALF + 1])
    assert inside[0]  # the command sits on a failed offset: it leaves at the escape slew


def test_an_offset_that_only_just_slacks_the_line_counts_as_taut():
    """Rows 6-9 taut but deep in the tongue (a_c 0.3-0.5 m under a 1.6 m wave); row 4
    (offset +2) far out of it (a_c 5 m) with a linear a_s a little below the wave: within
    SLACK_TOLERANCE it counts as taut and wins; a deeper slack (a_s 1.3 m) does not."""
    critical = [1, 1, 1, 0.2, 5, 0.2, 0.3, 0.4, 0.5, 0.4, 1, 1, 1]
    slack = [1.0] * 4 + [1.5] + [1.0] + [3.0] * 7
    assert 1.5 < 1.6 < SLACK_TOLERANCE * 1.5 and 1.6 > SLACK_TOLERANCE * 1.3
    assert _pick(_table(critical, slack), 7.0, 1.6) == pytest.approx(STROKES[HALF + 2])
    slack[4] = 1.3
    assert _pick(_table(critical, slack), 7.0, 1.6) == pytest.approx(STROKES[HALF - 2])


def _first_failure(inside_on_the_way: float) -> float:
    """Seconds on the target until the safeguard marks it, for a sub-harmonic envelope
    E = 0.02 (1 + t / 2) rad growing on the target after a move whose steps were (1) or
    were not (0) inside the tongue."""
    law = load_policy("TLSPARTensioner-v1/detuning")
    law.reset(1)
    v = 0.5 * 2.0 * plant("tlspar").w1
    held, start = np.array([0.005]), np.array([-0.005])
    law._remember("inside", np.zeros(1))[:] = inside_on_the_way
    law.failed_offsets(np.array([0.02]), held, start, np.array([v]))  # moving
    for k in range(1, 4000):
        t = k * law.control_dt
        failed = law.failed_offsets(np.array([0.02 * (1 + t / 2.0)]), held, held.copy(),
                                    np.array([v]))
        if failed.any():
            return t
    return math.inf


def test_after_a_move_through_the_tongue_the_safeguard_waits_longer():
    """The envelope ring of a move through the tongue is not judged as growth: judging
    starts DWELL_CROSSED sub-harmonic periods after such a move, DWELL after one outside
    it. From the start t_d (the first control step past it) the least envelope is E(t_d),
    so E passes GROWTH x E(t_d) within a step of t = 2 (GROWTH (1 + t_d / 2) - 1)."""
    period = 2 * math.pi / (0.5 * 2.0 * plant("tlspar").w1)
    plain, crossed = _first_failure(0.0), _first_failure(1.0)
    dt = load_policy("TLSPARTensioner-v1/detuning").control_dt
    for got, dwell in ((plain, DWELL), (crossed, DWELL_CROSSED)):
        t_d = (math.floor(dwell * period / dt) + 1) * dt
        assert 0 < got - 2 * (GROWTH * (1 + t_d / 2) - 1) <= dt + 1e-9


def _estimates(floater: str, options: list, stroke: float, duration: float) -> tuple:
    """Run episodes with the ram held at `stroke` (fraction of s_max, from the first step)
    and feed the detuning law's estimators the observations: (T_hat (N), irregularity)
    of each episode at the end."""
    from tether_env.envs.floater_env import TetheredFloaterVectorEnv

    control = "tensioner"
    settings = EnvSettings(floater=floater, control=control, episode_duration=duration)
    n = len(options)
    venv = TetheredFloaterVectorEnv(n, settings=settings)
    obs, _ = venv.reset(seed=list(range(n)), options=options)
    law = load_policy(f"{'TLSPAR' if floater == 'tlspar' else 'SPM'}Tensioner-v1/detuning",
                      env=settings)
    law.reset(n)
    action = np.full((n, 1), stroke, np.float32)
    for _ in range(settings.max_steps):
        obs, *_ = venv.step(action)
        ch = {c: np.asarray(obs, float)[:, CH[c]] for c in law.needs()}
        w = law.wave_frequency(ch)
        envelope, _ = law.subharmonic_envelope(ch, w)
        t_hat = law.ripple_pretension(ch, w, envelope)
    return t_hat, law._memory["irregularity"]


@pytest.mark.parametrize("floater, amplitude", [("spm", 0.015), ("tlspar", 0.03)])
def test_the_tension_ripple_reads_the_installed_pretension(floater, amplitude):
    """Regular waves below the tongue's reach at installations 0.8 and 1.2 T0, the ram
    held at 0 or +0.6 s_max: the installed pretension (the env's, which the law does not
    see) is read from the tension ripple to 4 % after 40 s; half a tension-grid step is
    5-5.5 % of T0."""
    p = plant(floater)
    options = [{"sea": {"kind": "regular", "omega": ratio * p.w1, "amplitude": amplitude},
                "pretension_fraction": frac, "initial_pitch": 0.0}
               for frac in (0.8, 1.2) for ratio in (1.8, 2.2)]
    truth = np.array([o["pretension_fraction"] for o in options]) * p.pretension
    for stroke in (0.0, 0.6):
        t_hat, irregular = _estimates(floater, options, stroke, 40.0)
        assert np.all(irregular < 1e-3)
        assert np.abs(t_hat / truth - 1).max() < 0.04


def test_an_irregular_sea_is_not_read_as_a_regular_wave():
    """A JONSWAP sea (gamma 3.3 and 1) at 2 w1: the recurrence residual marks it irregular
    (above IRREGULAR_LIMIT) and the ripple gives no pretension (the fit's is used)."""
    p = plant("tlspar")
    options = [{"sea": {"kind": "jonswap", "hs": 0.06, "tp": math.pi / p.w1, "gamma": g},
                "pretension_fraction": 1.0} for g in (1.0, 3.3)]
    t_hat, irregular = _estimates("tlspar", options, 0.0, 40.0)
    assert np.all(irregular > 10 * IRREGULAR_LIMIT)
    assert np.all(np.isnan(t_hat))
