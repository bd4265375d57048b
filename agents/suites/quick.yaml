name: quick
description: >-
  Smoke-size suite (elastic tether only, one seed, 60 s episodes, seed pitch 0.01 rad).
  Regular-wave grids across the principal tongue (w / w1 x a / a_c, a_c from the Floquet map;
  cells above 0.9 of the breaking limit are capped there), one installation error (SPM,
  0.85 T0) at a tongue cell and one narrow-band JONSWAP per floater at Tp = 2 pi / (2 w1),
  Hs 0.95 of the env's limit: the JONSWAP cells develop no sub-harmonic pitch (passive
  below 0.02 rad, not in the tongue), as found by running.
seeds: [0]
episode_duration: 60
initial_pitch: 0.01
cases:
  - grid: {name: spm_grid, floater: spm, omega_ratios: [1.8, 1.9, 2.0],
           amplitude_ratios: [1.0, 1.6]}
  - grid: {name: tlspar_grid, floater: tlspar, omega_ratios: [1.9, 1.95, 2.0],
           amplitude_ratios: [1.3, 2.0]}
  - {name: spm_pretension_0.85, floater: spm, group: pretension, pretension_fraction: 0.85,
     sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.0364}}
  - {name: spm_jonswap_narrow, floater: spm, group: jonswap,
     sea: {kind: jonswap, hs: 0.0447, peak_ratio: 2.0, gamma: 10.0}}
  - {name: tlspar_jonswap_narrow, floater: tlspar, group: jonswap,
     sea: {kind: jonswap, hs: 0.1004, peak_ratio: 2.0, gamma: 10.0}}
sweeps:
  - {policy: SPMDamper-v1/constant, param: fraction, values: [0.1, 0.3]}
