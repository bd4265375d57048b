name: quick
description: >-
  Smoke-size suite: elastic tether, one seed, 60 s episodes.
  Found by running the passive floater (nominal pretension, seed pitch 0.01 rad): the
  simulated tongue is centred on 2 w1 as the Floquet map says but its growth within an
  episode needs a/a_c of about 1.3 (120 s) to 1.6 (60 s), and it is narrow: in 120 s SPM grows
  at w/w1 1.95-2.05 from a/a_c 1.3-1.6 (2.1 only weakly, 0.013 rad at a/a_c 1.7), nothing at
  a/a_c 1 or at 1.8-1.9 and 2.2; TLSPAR at 1.95-2.05 from 1.3-1.6, at 1.9 and 2.1 only at
  a/a_c 3. JONSWAP at Tp = 2 pi / (2 w1) with Hs at 0.95 of the env's limit, narrow (gamma 10)
  and broad (gamma 1, 3.3): no case develops sub-harmonic pitch (passive at most 0.003 rad
  over 2-3 seeds in 120-200 s, also with the peak at 1.85-1.95 w1): within the env's limits
  irregular seas stay outside the tongue, and these cells measure what a policy costs (energy,
  harmonic change) where there is nothing to remove. Each seed draws the seed pitch
  (0.5-1.5 x initial_pitch, either sign: agents.suites.Case.options), so the seeds of a
  regular cell are distinct episodes; seeds also draw the JONSWAP phases. Paper tables:
  SPM_06-09 (w 4.2-5.2 rad/s, near w1) put their harmonic resonance in the +-25 % band
  around w1 that the sub-harmonic metric measures, so their wave ratio excludes them from
  the tongue cells (agents.score.in_tongue); SPM_03 (9.0 rad/s, 1.87 w1) shows none at nominal
  pretension in 120 s although the test did; no TLSPAR test case reaches 0.02 rad.
  Resolved grids: SPM (w1 4.8180 rad/s, a_c 2.257 cm; a/a_c 1.3, 2): w/w1 1.95: 9.395 rad/s, a = 2.93, 4.45 cm; w/w1 2: 9.636 rad/s, a = 2.93, 4.24 cm; w/w1 2.05: 9.877 rad/s, a = 2.93, 4.03 cm. TLSPAR (w1 3.2171 rad/s, a_c 2.381 cm; a/a_c 1.6, 3): w/w1 1.9: 6.113 rad/s, a = 3.81, 7.14 cm; w/w1 2: 6.434 rad/s, a = 3.81, 7.14 cm; w/w1 2.1: 6.756 rad/s, a = 3.81, 7.14 cm.
  Pretension cells: the installation at a fraction of T0 in a regular wave at w/w1 (of that installation's own w1) and a/a_c (nominal a_c): SPM w/w1 2, a/a_c 1.6 (capped at 0.9 of the breaking limit) at 0.85 T0. Found (passive, 120 s): in the tongue at 0.7 and 0.85 T0 (SPM 0.21, 0.16 rad) and at every fraction for TLSPAR (0.08-0.10 rad); SPM at 1.15 and 1.3 T0 stays out (0.001, 0). The *_nominal_cell cases keep the nominal tongue cell's wave: the error detunes it (passive 0 at 0.7 and 1.3 T0, both floaters).
seeds: [0]
episode_duration: 60
initial_pitch: 0.01
cases:
  - grid: {name: spm_grid, floater: spm, omega_ratios: [1.95, 2.0, 2.05],
           amplitude_ratios: [1.3, 2.0]}
  - grid: {name: tlspar_grid, floater: tlspar, omega_ratios: [1.9, 2.0, 2.1],
           amplitude_ratios: [1.6, 3.0]}
  - {name: spm_pretension_0.85, floater: spm, group: pretension, pretension_fraction: 0.85, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_jonswap_narrow_g10, floater: spm, group: jonswap, sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 10.0}}
  - {name: tlspar_jonswap_narrow_g10, floater: tlspar, group: jonswap, sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 10.0}}
sweeps:
  - {policy: SPMDamper-v1/constant, param: fraction, values: [0.05, 0.2]}
  - {policy: SPMDamper-v1/skyhook, param: level, values: [0.3]}
  - {policy: TLSPARDamper-v1/skyhook, param: level, values: [0.3]}
