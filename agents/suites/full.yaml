name: full
description: >-
  Everything in paper over 5 seeds, plus model mismatch: tongue cells on the lumped-mass line (policies tuned on the elastic one).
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
  Resolved grids: SPM (w1 4.8180 rad/s, a_c 2.257 cm; a/a_c 1, 1.3, 1.6, 2): w/w1 1.9: 9.154 rad/s, a = 2.26, 2.93, 3.61, 4.51 cm; w/w1 1.95: 9.395 rad/s, a = 2.26, 2.93, 3.61, 4.45 cm; w/w1 2: 9.636 rad/s, a = 2.26, 2.93, 3.61, 4.24 cm; w/w1 2.05: 9.877 rad/s, a = 2.26, 2.93, 3.61, 4.03 cm; w/w1 2.1: 10.118 rad/s, a = 2.26, 2.93, 3.61, 3.85 cm. TLSPAR (w1 3.2171 rad/s, a_c 2.381 cm; a/a_c 1, 1.6, 2, 3): w/w1 1.9: 6.113 rad/s, a = 2.38, 3.81, 4.76, 7.14 cm; w/w1 1.95: 6.273 rad/s, a = 2.38, 3.81, 4.76, 7.14 cm; w/w1 2: 6.434 rad/s, a = 2.38, 3.81, 4.76, 7.14 cm; w/w1 2.05: 6.595 rad/s, a = 2.38, 3.81, 4.76, 7.14 cm; w/w1 2.1: 6.756 rad/s, a = 2.38, 3.81, 4.76, 7.14 cm.
  Pretension cells: the installation at a fraction of T0 in a regular wave at w/w1 (of that installation's own w1) and a/a_c (nominal a_c): SPM w/w1 2, a/a_c 1.6 (capped at 0.9 of the breaking limit) at 0.7, 0.85, 1.15, 1.3 T0; TLSPAR w/w1 2, a/a_c 2 (capped at 0.9 of the breaking limit) at 0.7, 0.85, 1.15, 1.3 T0. Found (passive, 120 s): in the tongue at 0.7 and 0.85 T0 (SPM 0.21, 0.16 rad) and at every fraction for TLSPAR (0.08-0.10 rad); SPM at 1.15 and 1.3 T0 stays out (0.001, 0). The *_nominal_cell cases keep the nominal tongue cell's wave: the error detunes it (passive 0 at 0.7 and 1.3 T0, both floaters).
seeds: [0, 1, 2, 3, 4]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_grid, floater: spm, omega_ratios: [1.9, 1.95, 2.0, 2.05, 2.1],
           amplitude_ratios: [1.0, 1.3, 1.6, 2.0]}
  - grid: {name: tlspar_grid, floater: tlspar, omega_ratios: [1.9, 1.95, 2.0, 2.05, 2.1],
           amplitude_ratios: [1.0, 1.6, 2.0, 3.0]}
  - {name: SPM_01, floater: spm, group: paper_table, sea: {kind: regular, omega: 12.6, amplitude: 0.01793}}
  - {name: SPM_02, floater: spm, group: paper_table, sea: {kind: regular, omega: 10.5, amplitude: 0.02219}}
  - {name: SPM_03, floater: spm, group: paper_table, sea: {kind: regular, omega: 9.0, amplitude: 0.0344}}
  - {name: SPM_04, floater: spm, group: paper_table, sea: {kind: regular, omega: 7.9, amplitude: 0.02577}}
  - {name: SPM_05, floater: spm, group: paper_table, sea: {kind: regular, omega: 7.0, amplitude: 0.03169}}
  - {name: SPM_06, floater: spm, group: paper_table, sea: {kind: regular, omega: 5.2, amplitude: 0.03173}}
  - {name: SPM_07, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.8, amplitude: 0.01804}}
  - {name: SPM_08, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.5, amplitude: 0.02717}}
  - {name: SPM_09, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.2, amplitude: 0.01619}}
  - {name: TLSPAR_01, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 10.4, amplitude: 0.01215}}
  - {name: TLSPAR_02, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 9.2, amplitude: 0.01267}}
  - {name: TLSPAR_03, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 8.0, amplitude: 0.02263}}
  - {name: TLSPAR_04, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 6.7, amplitude: 0.01817}}
  - {name: TLSPAR_05, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 6.2, amplitude: 0.02501}}
  - {name: TLSPAR_06, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 5.5, amplitude: 0.03025}}
  - {name: spm_pretension_0.7_nominal_cell, floater: spm, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_pretension_0.7, floater: spm, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_pretension_0.85, floater: spm, group: pretension, pretension_fraction: 0.85, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_pretension_1.15, floater: spm, group: pretension, pretension_fraction: 1.15, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.035969}}
  - {name: spm_pretension_1.3_nominal_cell, floater: spm, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_pretension_1.3, floater: spm, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.031165}}
  - {name: tlspar_pretension_0.7_nominal_cell, floater: tlspar, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_pretension_0.7, floater: tlspar, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_pretension_0.85, floater: tlspar, group: pretension, pretension_fraction: 0.85, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_pretension_1.15, floater: tlspar, group: pretension, pretension_fraction: 1.15, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_pretension_1.3_nominal_cell, floater: tlspar, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_pretension_1.3, floater: tlspar, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, installed_omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: spm_jonswap_narrow_g10, floater: spm, group: jonswap, sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 10.0}}
  - {name: spm_jonswap_broad_g3.3, floater: spm, group: jonswap, sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 3.3}}
  - {name: spm_jonswap_broad_g1, floater: spm, group: jonswap, sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 1.0}}
  - {name: tlspar_jonswap_narrow_g10, floater: tlspar, group: jonswap, sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 10.0}}
  - {name: tlspar_jonswap_broad_g3.3, floater: tlspar, group: jonswap, sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 3.3}}
  - {name: tlspar_jonswap_broad_g1, floater: tlspar, group: jonswap, sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 1.0}}
  - {name: spm_lumped_w2_a1.6, floater: spm, tether: lumped, group: mismatch, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.036119}}
  - {name: spm_lumped_w2_a2, floater: spm, tether: lumped, group: mismatch, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.045148}}
  - {name: tlspar_lumped_w2_a2, floater: tlspar, tether: lumped, group: mismatch, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.047625}}
  - {name: tlspar_lumped_w2.05_a3, floater: tlspar, tether: lumped, group: mismatch, sea: {kind: regular, omega_ratio: 2.05, amplitude: 0.071437}}
sweeps:
  - {policy: SPMDamper-v1/constant, param: fraction, values: [0.05, 0.2, 0.5]}
  - {policy: TLSPARDamper-v1/constant, param: fraction, values: [0.05, 0.2, 0.5]}
  - {policy: SPMDamper-v1/skyhook, param: level, values: [0.1, 0.3, 0.6]}
  - {policy: TLSPARDamper-v1/skyhook, param: level, values: [0.1, 0.3, 0.6]}
