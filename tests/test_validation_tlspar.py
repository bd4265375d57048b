"""The TLSPAR spar through the same validation commands (physics.md 6.2).

The paper gives the spar's decay damping (about 3 %) and says its sub-harmonic response is
purer than the buoy's (little harmonic background); these are what is checked.
"""

import numpy as np
import pytest

from tests.conftest import cli_json
from tether_env.config.floater import load_floater
from tether_env.experiments.decay import run_decay
from tether_env.experiments.paper_cases import TLSPAR
from tether_env.experiments.regular import run_regular
from tether_env.experiments.validation import tongue_scan

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def tlspar():
    return load_floater("tlspar")


@pytest.mark.parametrize("tether", ["elastic", "rigid", "lumped"])
def test_decay_about_three_percent(tlspar, tether):
    res = run_decay(tlspar, tether=tether)
    assert 0.025 <= res.decay.damping_ratio <= 0.035
    assert res.decay.frequency == pytest.approx(res.linear_frequency, rel=0.01)


def test_test_table_runs_cleanly(tlspar):
    for res in run_regular(tlspar, TLSPAR, duration=150):
        assert not res.events.diverged and res.events.min_tension > 0, res.case.name
        assert res.channels["pitch"]["harmonic"] > 0


def test_subharmonic_is_purer_than_the_buoys(tlspar):
    """At 4 cm a tongue opens around 2 w1 where the spar's sub-harmonic pitch dominates its
    harmonic pitch by more than the buoy's best ratio at its SPM_03 amplitude."""
    w1 = run_decay(tlspar).decay.frequency
    scan = tongue_scan(tlspar, 0.04, np.arange(6.0, 6.91, 0.1))
    assert any((lo or 6.0) * 0.97 <= 2 * w1 <= (hi or 6.9) * 1.03 for lo, hi in scan["bands"])
    spm = tongue_scan(load_floater("spm"), 0.0344, np.arange(9.4, 10.01, 0.1))
    assert scan["ratio"].max() > spm["ratio"].max()


def test_commands_run_for_tlspar():
    decay = cli_json("decay", "tlspar")
    assert 0.025 <= decay["damping_ratio"] <= 0.035
    run = cli_json("regular", "tlspar", "--omega", "6.2", "--amplitude", "0.02501",
                   "--duration", "60")
    assert set(run["channels"]) == {"pitch", "surge", "heave", "tether_angle", "tension"}
