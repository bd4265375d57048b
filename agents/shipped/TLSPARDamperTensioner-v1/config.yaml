# PPO on the TLSPAR spar's damper-tensioner id, driving the tensioner only: the shipped
# policy TLSPARDamperTensioner-v1/ppo (agents/shipped/TLSPARDamperTensioner-v1/, trained by
# `tether-agents train agents/configs/tlspar_damper_tensioner.yaml --out DIR`). Session 18:
# tlspar_tensioner.yaml with residual.actuators [tensioner], so the damper keeps the passive
# baseline's command (off). The id's best tuned baseline is the detuning law, the damper
# off; PPO steering the damper as well lost to it in 10 of 17 cells, and the loss was the
# ram's and the damper's work (benchmarks/reward_ablation/README.md, session 18). The rest
# of this header is tlspar_tensioner.yaml's. PPO chooses the stroke every
# 2.5 s from what the detuning law's tongue map says of the sea it estimates, through a 3-s
# lag. Why this shape (benchmarks/reward_ablation/README.md, sessions 16-18):
# - the right stroke depends on the wave frequency, its amplitude and the pretension, not
#   monotonically in any of them, and one observation gives none of them: PPO sees the
#   map's margins at each candidate stroke instead (residual.observe_margins);
# - the ram's positive work makes per-step exploration noise cost several full pull-ins an
#   episode, which drove every earlier tensioner run to a stroke limit: a decision every
#   2.5 s, low-passed, costs little (residual.decision_interval, correction_lag);
# - with action cost 0.01 a pumped episode outweighs a full pull-in 500 to 1 in the
#   reward, 80 to 1 in the score: 0.1 brings the reward near the score's trade.
env_id: tether_env:TLSPARDamperTensioner-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 24 decisions of 2.5 s
  # Training seas (w1 = 3.2171 rad/s, a_c = 2.381 cm), each number drawn uniformly per
  # episode: 60 % regular waves in the tongue's band, w/w1 1.88-2.12 and a = 2.86-7.14 cm
  # (a/a_c 1.2-3.0); 10 % each just below (1.6-1.88) and above (2.12-2.4), a = 2.38-7.14
  # cm, where a wrong stroke moves the spar into a tongue; 20 % JONSWAP peaked at 1.9-2.1 w1.
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.88, 2.12], amplitude: [0.0286, 0.0714]}
      - {kind: regular, omega_ratio: [1.6, 1.88], amplitude: [0.0238, 0.0714]}
      - {kind: regular, omega_ratio: [2.12, 2.4], amplitude: [0.0238, 0.0714]}
      - {kind: jonswap, hs: [0.04, 0.09], tp: [0.93, 1.03], gamma: [1.0, 10.0]}
    weights: [0.6, 0.1, 0.1, 0.2]
  pretension_range: [0.85, 1.15]  # installation pretension drawn per episode: T0 +-15 %
  initial_pitch: 0.01      # rad, std of the random initial pitch (the suite's 0.005-0.015)
  reward: subharmonic      # the pitch band-passed around w1 and the actuator energy
  action_cost: 0.1         # the energy term's weight (header)
# Residual on passive at scale 1 (agents/residual.py): the damper stays off; u = 0 holds the
# stroke at 0, u = +-1 is +-s_max. PPO sees the stroke channel and the margins; its u is
# held for each decision.
residual:
  baseline: passive
  scale: 1.0
  observe_baseline: false
  observe_margins: true    # ln(a_c / a_hat), ln(a_s / a_hat) at the 7 offsets, seen, a_hat, log10 E
  channels: [stroke]       # of the env's channels, PPO sees the stroke only
  decision_interval: 2.5   # s: 50 control steps per PPO step, rewards summed
  correction_lag: 3.0      # s: first-order lag on u
  actuators: [tensioner]   # PPO drives the stroke; the damper keeps passive's command (off)
n_envs: 32
total_timesteps: 120000    # PPO steps = decisions (x 50 control steps: 6M env steps)
seed: 0
torch_threads: 1           # one torch thread: reproducible on CPU
checkpoint_every: 20000
ppo:
  learning_rate: 3.0e-4
  n_steps: 16              # 512 decisions per rollout, 21 episodes of 24 decisions
  batch_size: 128
  n_epochs: 10
  gamma: 0.99              # per decision: a horizon of about 250 s, beyond the episode
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
  log_std_init: -1.5       # std 0.22 s_max per decision, before the lag
  normalize: true
validation:                # the learning curve (agents/validation.py)
  suite: quick             # its regular-wave tongue cells of the id's floater
  seeds: [7001, 7002]      # not quick's seed 0; training draws from its own generator
  evaluations: 12
benchmark:
  suite: quick
  first_seed: 1000000      # `tether-agents benchmark CONFIG` (the config's own episodes)
  episodes: 64
  representative: -1
  band: 0.25
