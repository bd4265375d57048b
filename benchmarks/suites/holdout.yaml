name: holdout
description: >-
  Held-out regular cells for the baselines' targets (issue 13): omegas, amplitudes,
  pretension errors and seeds used neither by the tuning (agents/tuning.py) nor by the
  built-in suites; 120 s episodes. Run: tether-agents benchmark benchmarks/suites/holdout.yaml
  --out runs/holdout
seeds: [5000, 5001]
episode_duration: 120
initial_pitch: 0.01
cases:
  - {name: spm_w1.92_a4.2cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.92, amplitude: 0.042}}
  - {name: spm_w1.97_a3.8cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.97, amplitude: 0.038}}
  - {name: spm_w2.02_a4.4cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.02, amplitude: 0.044}}
  - {name: spm_w1.93_a4.8cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.93, amplitude: 0.048}}
  - {name: spm_w1.88_a4.5cm_p0.85, floater: spm, group: pretension, pretension_fraction: 0.85, sea: {kind: regular, omega_ratio: 1.88, amplitude: 0.045}}
  - {name: spm_w1.83_a4.5cm_p0.75, floater: spm, group: pretension, pretension_fraction: 0.75, sea: {kind: regular, omega_ratio: 1.83, amplitude: 0.045}}
  - {name: spm_w1.97_a4cm_p0.95, floater: spm, group: pretension, pretension_fraction: 0.95, sea: {kind: regular, omega_ratio: 1.97, amplitude: 0.04}}
  - {name: spm_w1.86_a5cm_p0.7, floater: spm, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 1.86, amplitude: 0.05}}
  - {name: spm_w2_a4.6cm_p1.1, floater: spm, group: pretension, pretension_fraction: 1.1, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.046}}
  - {name: tlspar_w1.97_a8cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.97, amplitude: 0.08}}
  - {name: tlspar_w1.93_a9cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.93, amplitude: 0.09}}
  - {name: tlspar_w1.98_a6cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.98, amplitude: 0.06}}
  - {name: tlspar_w2.03_a7cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.03, amplitude: 0.07}}
  - {name: tlspar_w2.08_a9cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.08, amplitude: 0.09}}
  - {name: tlspar_w1.82_a4cm_p0.7, floater: tlspar, group: pretension, pretension_fraction: 0.7, sea: {kind: regular, omega_ratio: 1.82, amplitude: 0.04}}
  - {name: tlspar_w1.9_a7cm_p0.8, floater: tlspar, group: pretension, pretension_fraction: 0.8, sea: {kind: regular, omega_ratio: 1.9, amplitude: 0.07}}
  - {name: tlspar_w2.1_a8.5cm_p1.3, floater: tlspar, group: pretension, pretension_fraction: 1.3, sea: {kind: regular, omega_ratio: 2.1, amplitude: 0.085}}
  - {name: tlspar_w2_a7.5cm_p1.2, floater: tlspar, group: pretension, pretension_fraction: 1.2, sea: {kind: regular, omega_ratio: 2.0, amplitude: 0.075}}
