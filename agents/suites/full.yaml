name: full
description: >-
  Everything in paper plus model-mismatch cells (lumped-mass line, tongue cells) over 5 seeds.
  Regular-wave grids across the principal tongue, w / w1 in 1.8-2.2 x a / a_c (a_c = the
  principal tongue's minimum critical amplitude of the project's Floquet map: SPM 0.0226 m,
  TLSPAR 0.0237 m; cells above 0.9 of the breaking limit are capped there and record the
  ratio they got: SPM a/a_c 2 at w/w1 >= 2.0). Found by running (passive, 120 s, seed pitch
  0.01 rad): the simulated tongue sits below the Floquet one, SPM cells grow at w/w1 1.8-1.95
  from a/a_c ~1-1.5 and not at 2.05-2.2; TLSPAR at 1.9-2.0 from a/a_c ~1.3-2 and at 2.05-2.1
  only at a/a_c 3. The paper's test tables (physics.md 6.1 and 6.2; SPM_03 and SPM_02 lie
  near the SPM tongue). Installation pretension errors 0.7-1.3 T0 at a tongue cell. JONSWAP
  at Tp = 2 pi / (2 w1), narrow (gamma 10) and broad (gamma 1 and 3.3), Hs 0.95 of the env's
  limit (SPM 0.045 m, TLSPAR 0.100 m): none develops sub-harmonic pitch (passive below
  0.005 rad over 3 seeds, 120-200 s; one TLSPAR seed at peak 1.95 w1, gamma 10 reached
  0.023 rad in 200 s): irregular seas stay outside the tongue within the env's limits.
seeds: [0, 1, 2, 3, 4]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_grid, floater: spm, omega_ratios: [1.8, 1.9, 2.0, 2.1, 2.2],
           amplitude_ratios: [0.7, 1.0, 1.5, 2.0]}
  - {name: SPM_01, floater: spm, group: paper_table, sea: {kind: regular, omega: 12.6, amplitude: 0.01793}}
  - {name: SPM_02, floater: spm, group: paper_table, sea: {kind: regular, omega: 10.5, amplitude: 0.02219}}
  - {name: SPM_03, floater: spm, group: paper_table, sea: {kind: regular, omega: 9.0, amplitude: 0.0344}}
  - {name: SPM_04, floater: spm, group: paper_table, sea: {kind: regular, omega: 7.9, amplitude: 0.02577}}
  - {name: SPM_05, floater: spm, group: paper_table, sea: {kind: regular, omega: 7.0, amplitude: 0.03169}}
  - {name: SPM_06, floater: spm, group: paper_table, sea: {kind: regular, omega: 5.2, amplitude: 0.03173}}
  - {name: SPM_07, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.8, amplitude: 0.01804}}
  - {name: SPM_08, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.5, amplitude: 0.02717}}
  - {name: SPM_09, floater: spm, group: paper_table, sea: {kind: regular, omega: 4.2, amplitude: 0.01619}}
  - {name: spm_pretension_0.7, floater: spm, group: pretension, pretension_fraction: 0.7,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.03612}}
  - {name: spm_pretension_0.85, floater: spm, group: pretension, pretension_fraction: 0.85,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.03612}}
  - {name: spm_pretension_1.15, floater: spm, group: pretension, pretension_fraction: 1.15,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.03612}}
  - {name: spm_pretension_1.3, floater: spm, group: pretension, pretension_fraction: 1.3,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.03612}}
  - {name: spm_jonswap_narrow, floater: spm, group: jonswap,
     sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 10.0}}
  - {name: spm_jonswap_broad_3.3, floater: spm, group: jonswap,
     sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 3.3}}
  - {name: spm_jonswap_broad_1, floater: spm, group: jonswap,
     sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 1.0}}
  - {name: spm_lumped_w1.9_a1.6, floater: spm, tether: lumped, group: mismatch,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.03612}}
  - {name: spm_lumped_w2.0_a1.6, floater: spm, tether: lumped, group: mismatch,
     sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.03612}}
  - grid: {name: tlspar_grid, floater: tlspar, omega_ratios: [1.8, 1.9, 2.0, 2.1, 2.2],
           amplitude_ratios: [0.7, 1.3, 2.0, 3.0]}
  - {name: TLSPAR_01, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 10.4, amplitude: 0.01215}}
  - {name: TLSPAR_02, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 9.2, amplitude: 0.01267}}
  - {name: TLSPAR_03, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 8.0, amplitude: 0.02263}}
  - {name: TLSPAR_04, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 6.7, amplitude: 0.01817}}
  - {name: TLSPAR_05, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 6.2, amplitude: 0.02501}}
  - {name: TLSPAR_06, floater: tlspar, group: paper_table, sea: {kind: regular, omega: 5.5, amplitude: 0.03025}}
  - {name: tlspar_pretension_0.7, floater: tlspar, group: pretension, pretension_fraction: 0.7,
     sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.0475}}
  - {name: tlspar_pretension_0.85, floater: tlspar, group: pretension, pretension_fraction: 0.85,
     sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.0475}}
  - {name: tlspar_pretension_1.15, floater: tlspar, group: pretension, pretension_fraction: 1.15,
     sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.0475}}
  - {name: tlspar_pretension_1.3, floater: tlspar, group: pretension, pretension_fraction: 1.3,
     sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.0475}}
  - {name: tlspar_jonswap_narrow, floater: tlspar, group: jonswap,
     sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 10.0}}
  - {name: tlspar_jonswap_broad_3.3, floater: tlspar, group: jonswap,
     sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 3.3}}
  - {name: tlspar_jonswap_broad_1, floater: tlspar, group: jonswap,
     sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 1.0}}
  - {name: tlspar_lumped_w1.95_a2.0, floater: tlspar, tether: lumped, group: mismatch,
     sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.0475}}
  - {name: tlspar_lumped_w2.0_a2.0, floater: tlspar, tether: lumped, group: mismatch,
     sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.0475}}
sweeps:
  - {policy: SPMDamper-v1/constant, param: fraction, values: [0.05, 0.1, 0.2, 0.5]}
  - {policy: TLSPARDamper-v1/constant, param: fraction, values: [0.05, 0.1, 0.2, 0.5]}
