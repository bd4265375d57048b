name: holdout2
description: >-
  A second set of held-out regular cells, made after the detuning rules of session 9 were
  chosen on quick (seeds 0-2) and benchmarks/suites/holdout.yaml, and run once to check
  them: omegas, amplitudes, pretension errors and seeds used by none of the tuning, the
  built-in suites or the first holdout; 120 s episodes. Run: tether-agents benchmark
  benchmarks/suites/holdout2.yaml --out runs/holdout2
seeds: [6100, 6101]
episode_duration: 120
initial_pitch: 0.01
cases:
  - {name: spm_w1.94_a3.6cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.94, amplitude: 0.036}}
  - {name: spm_w2.04_a4.2cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.04, amplitude: 0.042}}
  - {name: spm_w1.99_a4.4cm_p1, floater: spm, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.99, amplitude: 0.044}}
  - {name: spm_w1.91_a4cm_p0.9, floater: spm, group: pretension, pretension_fraction: 0.9, sea: {kind: regular, omega_ratio: 1.91, amplitude: 0.04}}
  - {name: spm_w2.07_a4cm_p1.2, floater: spm, group: pretension, pretension_fraction: 1.2, sea: {kind: regular, omega_ratio: 2.07, amplitude: 0.04}}
  - {name: spm_w1.8_a5cm_p0.75, floater: spm, group: pretension, pretension_fraction: 0.75, sea: {kind: regular, omega_ratio: 1.8, amplitude: 0.05}}
  - {name: tlspar_w1.95_a6.5cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.95, amplitude: 0.065}}
  - {name: tlspar_w2.05_a8cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.05, amplitude: 0.08}}
  - {name: tlspar_w2.12_a7cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 2.12, amplitude: 0.07}}
  - {name: tlspar_w1.99_a9.5cm_p1, floater: tlspar, group: regular_grid, pretension_fraction: 1.0, sea: {kind: regular, omega_ratio: 1.99, amplitude: 0.095}}
  - {name: tlspar_w1.88_a6cm_p0.85, floater: tlspar, group: pretension, pretension_fraction: 0.85, sea: {kind: regular, omega_ratio: 1.88, amplitude: 0.06}}
  - {name: tlspar_w2.06_a8cm_p1.15, floater: tlspar, group: pretension, pretension_fraction: 1.15, sea: {kind: regular, omega_ratio: 2.06, amplitude: 0.08}}
  - {name: tlspar_w1.85_a5cm_p0.75, floater: tlspar, group: pretension, pretension_fraction: 0.75, sea: {kind: regular, omega_ratio: 1.85, amplitude: 0.05}}
  - {name: tlspar_w2.15_a9cm_p1.25, floater: tlspar, group: pretension, pretension_fraction: 1.25, sea: {kind: regular, omega_ratio: 2.15, amplitude: 0.09}}
