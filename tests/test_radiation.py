"""Radiation memory: retardation functions, Ogilvie A(inf), state-space fit (physics.md s. 5).

Truth: closed forms for synthetic damping curves, and the shipped BEM databases themselves
(and, with Capytaine installed, its own infinite-frequency added mass).
"""

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.hydro import database, radiation
from tether_env.hydro.database import HydroDatabase

FLOATERS = ("spm", "tlspar")
# Bands carrying the wave energy (rad/s). They are also where B is resolved for the
# Ogilvie checks: the SPM grid starts at 1 rad/s, the TLSPAR one at 0.4 rad/s.
BANDS = {"spm": (1.0, 20.0), "tlspar": (0.5, 12.0)}
DIAG = ((0, 0), (1, 1), (2, 2))
FITTED = DIAG + ((0, 2),)


def synthetic_db(omega, damping, added_mass) -> HydroDatabase:
    """A database with the given (n, 3, 3) A and B and no excitation."""
    n = len(omega)
    zeros = np.zeros((n, 3), complex)
    return HydroDatabase(omega=np.asarray(omega, float), added_mass=added_mass,
                         radiation_damping=damping, froude_krylov=zeros, diffraction=zeros,
                         hydrostatic_stiffness=np.zeros((3, 3)), water_depth=1.0, draft=0.1,
                         cog_height=0.05, rho=1000.0, g=9.81, floater="synthetic")


def diag_db(omega, b_funcs, a_funcs) -> HydroDatabase:
    b = np.zeros((len(omega), 3, 3))
    a = np.zeros((len(omega), 3, 3))
    for k in range(3):
        b[:, k, k] = b_funcs[k](omega)
        a[:, k, k] = a_funcs[k](omega)
    return synthetic_db(omega, b, a)


@pytest.fixture(scope="module")
def dbs():
    return {name: database.load_for(load_floater(name)) for name in FLOATERS}


@pytest.fixture(scope="module")
def fits(dbs):
    return {name: radiation.fit_state_space(dbs[name], BANDS[name]) for name in FLOATERS}


def in_band(omega, band):
    return (omega >= band[0]) & (omega <= band[1])


# ------------------------------------------------------------------ closed-form kernels


def test_retardation_of_a_hat_is_exact_down_to_t_zero():
    # B = triangle of half-width h at c: K(t) = (2/pi) h cos(c t) [sin(h t/2)/(h t/2)]^2.
    c, h = 7.0, 2.0
    w = np.array([0.0, c - h, c, c + h, 20.0])
    b = np.array([0.0, 0.0, 1.0, 0.0, 0.0])
    t = np.array([0.0, 1e-14, 1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0, 100.0])
    exact = (2 / np.pi) * h * np.cos(c * t) * np.sinc(h * t / (2 * np.pi)) ** 2
    got = radiation.cosine_transform_linear(w, b, t)
    assert np.max(np.abs(got - exact)) < 1e-14 * np.max(np.abs(exact))
    assert got[0] == pytest.approx(2 / np.pi * h, rel=1e-15)  # t = 0: the trapezoid rule


def test_retardation_of_gaussian_damping_matches_closed_form():
    # B = b w^2 exp(-w^2/s^2): K = (2/pi) b (sqrt(pi)/2) s^3 e^{-(st/2)^2} (1/2 - (st/2)^2),
    # from the Gaussian cosine integral differentiated twice in t.
    s, bb = 10.0, 3.0
    omega = np.linspace(0.01, 60.0, 6000)  # fine: the interpolant is exact to ~3e-7
    db = diag_db(omega, [lambda w: bb * w**2 * np.exp(-(w / s) ** 2)] * 3,
                 [lambda w: np.zeros_like(w)] * 3)
    t = np.linspace(0.0, 3.0, 301)
    u = (s * t / 2) ** 2
    exact = (2 / np.pi) * bb * (np.sqrt(np.pi) / 2) * s**3 * np.exp(-u) * (0.5 - u)
    K = radiation.retardation(db, t, omega_cut=None)
    assert K.shape == (301, 3, 3)
    for k in range(3):
        assert np.max(np.abs(K[:, k, k] - exact)) < 1e-6 * np.max(np.abs(exact))
    assert np.all(K[:, 0, 1] == 0)


def test_taper_and_cut_only_change_the_damping_near_the_cut():
    omega = np.linspace(0.5, 40.0, 80)
    w, b = radiation.damping_nodes(omega, np.ones(80), omega_cut=30.0, taper=0.2)
    assert w[0] == 0 and b[0] == 0 and w[-1] == 30.0 and b[-1] == pytest.approx(0.0)
    assert np.all(b[(w >= 0.5) & (w <= 24.0)] == 1.0)
    assert np.all(np.diff(b[w >= 24.0]) <= 0)


def test_reliable_omega_max_stops_before_a_spike():
    omega = np.linspace(0.5, 30.0, 60)
    bump = lambda w: w**2 * np.exp(-w / 3)  # noqa: E731
    db = diag_db(omega, [bump] * 3, [lambda w: np.ones_like(w)] * 3)
    assert radiation.reliable_omega_max(db) == omega[-1]
    b = db.radiation_damping.copy()
    b[45, 1, 1] = -0.5 * b[:, 1, 1].max()  # an irregular-frequency dip in heave
    spiky = synthetic_db(omega, b, db.added_mass)
    cut = radiation.reliable_omega_max(spiky)
    assert 0.9 * omega[45] < cut < omega[45]


# ------------------------------------------------------------------ Ogilvie, BEM data


@pytest.mark.parametrize("name", FLOATERS)
def test_damping_rebuilt_from_kernel_matches_bem(dbs, name):
    db = dbs[name]
    t = radiation.time_grid(*radiation.default_time_grid(db))
    K = radiation.retardation(db, t)
    mask = in_band(db.omega, BANDS[name])
    w = db.omega[mask]
    b_back = radiation.rebuilt_damping(K, t, w)
    for i, j in DIAG:
        ref = db.radiation_damping[mask, i, j]
        err = np.max(np.abs(b_back[:, i, j] - ref)) / np.max(np.abs(ref))
        assert err < 0.02, f"{name} B[{i},{j}] rebuilt from K(t) off by {err:.2%} of max"


@pytest.mark.parametrize("name", FLOATERS)
def test_implied_infinite_added_mass_is_constant(dbs, name):
    db = dbs[name]
    res = radiation.added_mass_infinity(db)
    mask = in_band(res.omega, BANDS[name])
    for i, j in DIAG:
        per = res.per_omega[mask, i, j]
        spread = np.max(np.abs(per - res.value[i, j])) / abs(res.value[i, j])
        assert spread < 0.01, f"{name} A(inf)[{i},{j}] varies by {spread:.2%} over the band"
    # the public pieces give the same per-w values
    t = radiation.time_grid(*radiation.default_time_grid(db))
    K = radiation.retardation(db, t)
    again = radiation.implied_added_mass(db, K, t, res.omega[mask])
    assert np.allclose(again, res.per_omega[mask], rtol=1e-10, atol=1e-12)
    # heave does not couple to surge or pitch
    assert abs(res.value[0, 1]) < 1e-6 * res.value[1, 1]
    assert abs(res.value[1, 2]) < 1e-6 * np.sqrt(res.value[1, 1] * res.value[2, 2])


@pytest.mark.bem
@pytest.mark.parametrize("name", FLOATERS)
def test_ogilvie_added_mass_matches_capytaine_at_infinite_frequency(dbs, name):
    """Independent check: Capytaine's omega = inf radiation problem on the shipped mesh.
    Allowed 2 %: the damping beyond the cut (e.g. 22 rad/s for TLSPAR) is missing from the
    Ogilvie integral, which biases A(inf) up by (2/pi) int_cut^inf B/w^2 dw (~1 %)."""
    cpt = pytest.importorskip("capytaine")
    from tether_env.hydro.bem import make_body

    cfg = load_floater(name)
    body = make_body(cfg)
    dofs = ["Surge", "Heave", "Pitch"]
    problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=np.inf,
                                     water_depth=cfg.water_depth, rho=cfg.rho, g=cfg.g)
                for d in dofs]
    results = cpt.BEMSolver().solve_all(problems, progress_bar=False)
    bem = np.array([[r.added_mass[d] for d in dofs] for r in results]).T
    ogilvie = radiation.added_mass_infinity(dbs[name]).value
    scale = np.sqrt(np.outer(np.diag(bem), np.diag(bem)))
    for i, j in FITTED:
        err = abs(ogilvie[i, j] - bem[i, j]) / scale[i, j]
        assert err < 0.02, f"{name} A(inf)[{i},{j}]: Ogilvie vs Capytaine {err:.2%}"


# ------------------------------------------------------------------ state space, BEM data


@pytest.mark.parametrize("name", FLOATERS)
def test_state_space_reproduces_bem_coefficients(dbs, fits, name):
    db, ss = dbs[name], fits[name]
    keep = db.omega <= ss.omega_cut
    mask = in_band(db.omega, BANDS[name]) & keep
    w = db.omega[mask]
    a_model, b_model = ss.frequency_response(w)
    a_bem = 0.5 * (db.added_mass + np.swapaxes(db.added_mass, 1, 2))[mask] - ss.a_inf
    b_bem = 0.5 * (db.radiation_damping + np.swapaxes(db.radiation_damping, 1, 2))[mask]
    for model, ref, what in ((a_model, a_bem, "A - A(inf)"), (b_model, b_bem, "B")):
        peak = np.abs(np.diagonal(ref, axis1=1, axis2=2)).max(axis=0)
        for i, j in FITTED:
            err = np.max(np.abs(model[:, i, j] - ref[:, i, j])) / np.sqrt(peak[i] * peak[j])
            assert err <= 0.05, f"{name} {what}[{i},{j}]: error {err:.2%} of its scale"
    # the uncoupled heave terms are skipped and heave stays uncoupled in the model
    assert np.max(np.abs(a_model[:, 0, 1])) == 0 and np.max(np.abs(b_model[:, 1, 2])) == 0
    orders = ss.orders()
    assert orders["surge-heave"] == 0 and orders["heave-pitch"] == 0
    assert all(orders[n] > 0 for n in ("surge-surge", "heave-heave", "pitch-pitch",
                                       "surge-pitch"))
    assert ss.n_states <= 20
    assert all(t.converged for t in ss.terms) and not ss.notes


@pytest.mark.parametrize("name", FLOATERS)
def test_state_space_is_stable_fast_enough_and_symmetric(fits, name):
    ss = fits[name]
    lam = np.linalg.eigvals(ss.a_r)
    assert np.all(lam.real < 0)
    assert np.max(np.abs(lam)) <= ss.max_pole == 1000.0
    assert ss.fastest_pole * 1e-3 < 2.7  # RK4 at dt = 1 ms
    assert ss.a_r.shape == (ss.n_states, ss.n_states)
    assert ss.b_r.shape == (ss.n_states, 3) and ss.c_r.shape == (3, ss.n_states)
    k = ss.transfer(np.array([0.7, 3.0, 11.0]))
    assert np.allclose(k, np.swapaxes(k, 1, 2), rtol=1e-12, atol=0)  # K_15 = K_51
    assert np.allclose(ss.a_inf, ss.a_inf.T)


@pytest.mark.parametrize("name", FLOATERS)
def test_frequency_response_sign_convention_against_its_own_kernel(fits, name):
    # K(t) = C exp(A t) B transformed by the Ogilvie integrals gives back B and A - A(inf)
    ss = fits[name]
    t = radiation.time_grid(15.0, 5e-4)
    K = ss.kernel(t)
    w = np.linspace(*BANDS[name], 7)
    a_rel, b = ss.frequency_response(w)
    b_t = radiation.rebuilt_damping(K, t, w)
    a_t = -radiation.sine_transform(K, t, w) / w[:, None, None]
    scale_b, scale_a = np.abs(b).max(), np.abs(a_rel).max()
    assert np.max(np.abs(b_t - b)) < 1e-4 * scale_b
    assert np.max(np.abs(a_t - a_rel)) < 1e-4 * scale_a


def test_simulated_memory_force_is_damping_plus_added_mass(fits):
    """RK4 at dt = 1 ms, as in the simulator: for v = sin(w t) in pitch, the steady memory
    force F_mem = C x is B(w) v + (A(w) - A(inf)) dv/dt, for every DOF it acts on."""
    ss = fits["spm"]
    dt, w = 1e-3, 12.0
    n = int(8.0 / dt)
    x = np.zeros(ss.n_states)
    v_dir = np.array([0.0, 0.0, 1.0])

    def f(tt, xx):
        return ss.a_r @ xx + ss.b_r @ (v_dir * np.sin(w * tt))

    forces = np.empty((n, 3))
    for k in range(n):
        tt = k * dt
        k1 = f(tt, x)
        k2 = f(tt + dt / 2, x + dt / 2 * k1)
        k3 = f(tt + dt / 2, x + dt / 2 * k2)
        k4 = f(tt + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        forces[k] = ss.c_r @ x
    t = (np.arange(n) + 1) * dt
    tail = t > 5.0
    basis = np.column_stack([np.sin(w * t[tail]), w * np.cos(w * t[tail])])
    coef = np.linalg.lstsq(basis, forces[tail], rcond=None)[0]  # (2, 3): B, A - A(inf)
    a_rel, b = ss.frequency_response([w])
    assert coef[0] == pytest.approx(b[0, :, 2], rel=1e-4, abs=1e-9 * abs(b[0, 2, 2]))
    assert coef[1] == pytest.approx(a_rel[0, :, 2], rel=1e-4, abs=1e-9 * abs(a_rel[0, 2, 2]))


# ------------------------------------------------------------------ state space, synthetic


def _rational(s):
    """K^(s) = -(3/29)/(s + 3) + (3 (s + 2) - 5)/((s + 2)^2 + 25), with K^(0) = 0 and
    B = Re K^(i w) >= 0: K(t) = -(3/29) e^{-3t} + e^{-2t} (3 cos 5t - sin 5t)."""
    return -3 / 29 / (s + 3) + (3 * (s + 2) - 5) / ((s + 2) ** 2 + 25)


def test_fit_recovers_a_known_rational_kernel():
    omega = np.linspace(0.2, 40.0, 120)
    k = _rational(1j * omega)
    a_inf = 0.8
    db = diag_db(omega, [lambda w: _rational(1j * w).real] * 3,
                 [lambda w: a_inf + _rational(1j * w).imag / w] * 3)
    ss = radiation.fit_state_space(db, (0.5, 20.0), tol=1e-6, omega_cut=None,
                                   a_inf=a_inf * np.eye(3))
    for term in ss.terms[:3]:
        assert term.order == 3 and term.converged
        assert np.sort_complex(term.poles) == pytest.approx(
            np.sort_complex(np.array([-3, -2 - 5j, -2 + 5j])), rel=1e-6)
    a_rel, b = ss.frequency_response(omega)
    assert np.max(np.abs(b[:, 1, 1] - k.real)) < 1e-6 * np.max(np.abs(k.real))
    t = np.linspace(0.0, 4.0, 81)
    exact = -3 / 29 * np.exp(-3 * t) + np.exp(-2 * t) * (3 * np.cos(5 * t) - np.sin(5 * t))
    assert ss.kernel(t)[:, 2, 2] == pytest.approx(exact, abs=1e-6)
    assert ss.n_states == 9  # couplings are zero: skipped


def test_fast_poles_are_limited_and_reported():
    omega = np.linspace(0.2, 40.0, 120)
    db = diag_db(omega, [lambda w: _rational(1j * w).real] * 3,
                 [lambda w: 0.8 + _rational(1j * w).imag / w] * 3)
    ss = radiation.fit_state_space(db, (0.5, 20.0), tol=1e-6, max_order=3, omega_cut=None,
                                   a_inf=0.8 * np.eye(3), max_pole=4.0)
    assert np.max(np.abs(ss.poles)) <= 4.0 * (1 + 1e-9)
    assert np.all(ss.poles.real < 0)
    assert not all(t.converged for t in ss.terms[:3])
    assert any("limited" in note for note in ss.notes)
