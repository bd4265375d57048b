name: spm_holdout_b
description: SPM tongue cells in no suite (reward_ablation/README.md, twin-relative reward), 120 s, 3 seeds
seeds: [31, 32, 33]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_hold, floater: spm, omega_ratios: [1.97, 1.99, 2.01, 2.03],
           amplitude_ratios: [1.5, 1.9]}
