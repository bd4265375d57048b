name: spm_holdout_a
description: SPM tongue cells in no suite (reward_ablation/README.md, twin-relative reward), 120 s, 3 seeds
seeds: [21, 22, 23]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_hold, floater: spm, omega_ratios: [1.96, 1.98, 2.02, 2.04],
           amplitude_ratios: [1.4, 1.75]}
