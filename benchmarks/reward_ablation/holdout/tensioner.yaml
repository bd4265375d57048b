name: tensioner_holdout
description: SPM and TLSPAR tongue cells in no suite or training config (reward_ablation/README.md, tensioner), 120 s, 2 seeds
seeds: [41, 42]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_th, floater: spm, omega_ratios: [1.96, 2.01, 2.04], amplitude_ratios: [1.45, 1.8]}
  - grid: {name: tlspar_th, floater: tlspar, omega_ratios: [1.96, 2.01, 2.04], amplitude_ratios: [1.7, 2.4]}
