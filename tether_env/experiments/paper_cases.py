"""The regular-wave test tables of Ma et al. (2016), physics.md sections 6.1 and 6.2.

Wave frequency (rad/s) and amplitude (m) are authoritative; the tables' periods and
steepness are rounded derived values and are not used.
"""

from __future__ import annotations

from tether_env.experiments.regular import RegularCase

SPM = (
    RegularCase(12.6, 0.01793, name="SPM_01"),
    RegularCase(10.5, 0.02219, name="SPM_02"),
    RegularCase(9.0, 0.03440, name="SPM_03"),
    RegularCase(7.9, 0.02577, name="SPM_04"),
    RegularCase(7.0, 0.03169, name="SPM_05"),
    RegularCase(5.2, 0.03173, name="SPM_06"),
    RegularCase(4.8, 0.01804, name="SPM_07"),
    RegularCase(4.5, 0.02717, name="SPM_08"),
    RegularCase(4.2, 0.01619, name="SPM_09"),
)

TLSPAR = (
    RegularCase(10.4, 0.01215, name="TLSPAR_01"),
    RegularCase(9.2, 0.01267, name="TLSPAR_02"),
    RegularCase(8.0, 0.02263, name="TLSPAR_03"),
    RegularCase(6.7, 0.01817, name="TLSPAR_04"),
    RegularCase(6.2, 0.02501, name="TLSPAR_05"),
    RegularCase(5.5, 0.03025, name="TLSPAR_06"),
)

TABLES = {"spm": SPM, "tlspar": TLSPAR}

# Test observations the model is checked against (physics.md 6.1)
SPM_SUBHARMONIC_OBSERVED = {"SPM_03"}  # sub-harmonic pitch above harmonic in the test
SPM_NO_SUBHARMONIC = ("SPM_01", "SPM_05", "SPM_06", "SPM_09")  # away from 2 omega_1
