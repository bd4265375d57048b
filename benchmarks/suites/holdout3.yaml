name: holdout3
description: >-
  A third set of held-out regular cells, written after the tension-ripple pretension
  estimate of session 10 was chosen on quick (seeds 0-2), holdout and holdout2, and run once
  to check it: omegas, amplitudes, pretension errors and seeds used by none of the tuning,
  the built-in suites or the earlier holdouts; 120 s episodes. Run: tether-agents benchmark
  benchmarks/suites/holdout3.yaml --out runs/holdout3
seeds: [6200, 6201]
episode_duration: 120
initial_pitch: 0.01
cases:
  - {name: spm_w1.97_a3.2cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.97, amplitude: 0.032}}
  - {name: spm_w2.02_a3.8cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.02, amplitude: 0.038}}
  - {name: spm_w1.92_a4.6cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.92, amplitude: 0.046}}
  - {name: spm_w1.88_a4.2cm_p0.8, floater: spm, group: pretension, pretension_fraction: 0.8, sea: {kind: regular, omega_ratio: 1.88, amplitude: 0.042}}
  - {name: spm_w2.08_a3.9cm_p1.1, floater: spm, group: pretension, pretension_fraction: 1.1, sea: {kind: regular, omega_ratio: 2.08, amplitude: 0.039}}
  - {name: spm_w1.84_a4.8cm_p0.7, floater: spm, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 1.84, amplitude: 0.048}}
  - {name: spm_w2.03_a3.4cm_p1.3, floater: spm, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, omega_ratio: 2.03, amplitude: 0.034}}
  - {name: tlspar_w1.97_a5.5cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.97, amplitude: 0.055}}
  - {name: tlspar_w2.03_a7.5cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.03, amplitude: 0.075}}
  - {name: tlspar_w1.93_a8cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.93, amplitude: 0.08}}
  - {name: tlspar_w2.09_a6cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.09, amplitude: 0.06}}
  - {name: tlspar_w1.86_a7cm_p0.8, floater: tlspar, group: pretension, pretension_fraction: 0.8, sea: {kind: regular, omega_ratio: 1.86, amplitude: 0.07}}
  - {name: tlspar_w2_a6cm_p0.7, floater: tlspar, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.06}}
  - {name: tlspar_w2.12_a8.5cm_p1.2, floater: tlspar, group: pretension, pretension_fraction: 1.2, sea: {kind: regular, omega_ratio: 2.12, amplitude: 0.085}}
  - {name: tlspar_w1.95_a5cm_p1.3, floater: tlspar, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.05}}
