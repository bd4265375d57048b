"""The batched RK4 kernel against an independent solve_ivp (RK45) implementation of the same
floater model (tether_env.experiments.reference): SPM in regular waves, elastic and rigid
tether (the reference's rigid tether is in minimal coordinates, the kernel's a Lagrange
multiplier), 60 s each, every recorded sample compared."""

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import build_model
from tether_env.experiments.reference import record_times, reference_regular
from tether_env.experiments.regular import PERTURBATION, RegularCase, run_regular

CASES = [(9.8, 0.0344), (5.2, 0.0317)]  # (rad/s, m): sub-harmonic case, near pitch resonance
DURATION = 60.0  # s
TOLERANCE = 0.01  # of the channel's max abs (tension: of its dynamic part)


@pytest.fixture(scope="module")
def spm():
    return load_floater("spm")


@pytest.fixture(scope="module")
def models(spm):
    return {t: build_model(spm, tether=t) for t in ("elastic", "rigid")}


@pytest.mark.parametrize("tether", ["elastic", "rigid"])
@pytest.mark.parametrize("omega,amplitude", CASES)
def test_kernel_matches_solve_ivp_reference(spm, models, tether, omega, amplitude):
    model = models[tether]
    (res,) = run_regular(spm, [RegularCase(omega, amplitude)], duration=DURATION,
                         model=model, seed=0)
    # run_regular seeds the pitch-mode kick from default_rng(seed); start the reference there
    kick = PERTURBATION * np.random.default_rng(0).standard_normal()
    assert res.series[0, L.C_PITCH] == pytest.approx(kick, rel=1e-12)
    t, ref, wall = reference_regular(spm, omega, amplitude, DURATION, tether=tether,
                                     model=model, pitch0=kick)
    np.testing.assert_allclose(t, res.time, rtol=0, atol=1e-12)
    assert wall > 0
    for name in ("pitch", "surge", "heave", "tether_angle", "tension"):
        j = L.CHANNELS.index(name)
        r, k = ref[:, j], res.series[:, j]
        assert np.all(np.isfinite(k)) and np.all(np.isfinite(r))
        scale = np.max(np.abs(r - r.mean())) if name == "tension" else np.max(np.abs(r))
        err = np.max(np.abs(k - r))
        assert err < TOLERANCE * scale, (
            f"{tether} {omega} rad/s {name}: max |kernel - reference| = {err:.3g} "
            f"> {TOLERANCE:.0%} of {scale:.3g} (at t = {t[np.argmax(np.abs(k - r))]:.3f} s)")


@pytest.mark.parametrize("tether", ["elastic", "rigid"])
def test_reference_rest_is_equilibrium(spm, models, tether):
    """Still water, no kick: the reference stays at rest with the static tension (to the
    integrator's absolute tolerance: at rest RK45 steps out to the stability boundary of the
    stiff axial mode and keeps a ~atol-sized residue, 1e-9 m of stretch = 2e-5 N)."""
    t, ref, _ = reference_regular(spm, 5.0, 0.0, 2.0, tether=tether, model=models[tether])
    assert np.max(np.abs(ref[:, :4])) < 1e-8
    np.testing.assert_allclose(ref[:, L.C_TENSION], spm.buoyancy - spm.weight, rtol=1e-4)
    np.testing.assert_allclose(t, record_times(models[tether], 2.0))
