name: spm_holdout_a_deadband
description: spm_a.yaml's cells with the skyhook's deadband swept about its tuned 0.00464 and the constant damper at small fractions (reward_ablation/README.md, session 15)
seeds: [21, 22, 23]
episode_duration: 120
initial_pitch: 0.01
cases:
  - grid: {name: spm_hold, floater: spm, omega_ratios: [1.96, 1.98, 2.02, 2.04],
           amplitude_ratios: [1.4, 1.75]}
sweeps:
  - {policy: SPMDamper-v1/skyhook, param: deadband,
     values: [0.0003, 0.001, 0.002, 0.003, 0.004, 0.0044, 0.005, 0.0055]}
  - {policy: SPMDamper-v1/constant, param: fraction, values: [0.01, 0.05, 1.0]}
