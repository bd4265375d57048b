# SPM buoy: 1/200-scale single-point-mooring buoy of Ma et al. (2016), physics.md section 6.1.
# A plain cylinder, D = 0.100 m, H = 0.240 m, draft 0.150 m, on one 0.270 m tether.
name: spm
description: "1/200 SPM buoy on one pre-tensioned tether (Ma et al. 2016), model scale"
sections:                 # coaxial cylinders from the keel up
  - {diameter: 0.100, height: 0.240}
draft: 0.150              # m
mass: 1.035               # kg
pitch_inertia: 0.00786    # kg m^2, dry, about the CoG (physics.md section 3 explains why dry)
cog_height: 0.073         # m, L2 above the keel
water_depth: 0.420        # m, L1 + draft
tether:
  length: 0.270           # m, L1
  pretension: 1.400       # N; rho g V0 - m g = 1.405 N
  # Not given by the paper. Our choice: a thin stiff line, EA = 5000 N, i.e. an axial
  # stiffness EA/L1 = 1.85e4 N/m, 240x the heave hydrostatic stiffness rho g A_w = 77 N/m.
  axial_stiffness: 5000.0 # N
  axial_damping_ratio: 0.05
  diameter: 0.001         # m
  mass_per_length: 0.005  # kg/m
  drag_coefficient: 1.2
  segments: 10
damping:
  model: linear
  pitch_ratio: 0.035      # decay tests: 3-4 % of critical
  surge_ratio: 0.05       # not given by the paper; our choice
  heave_ratio: 0.02
  hull_drag_coefficient: 1.0
actuators:
  # Tensioner: +-5 mm of tether length (1 m at full scale) changes T0 by +-0.39 N (28 %).
  tensioner_stroke: 0.005
  tensioner_rate: 0.05
  tensioner_time_constant: 0.05
  # Keel-hinge rotary damper: c_max (1 - lambda)^2 adds about 0.2 of the pitch mode's critical
  # damping 2 J w1 (J w1 ~ 0.045 N m s at model scale).
  damper_max: 0.01
  damper_time_constant: 0.02
windage:                  # our choice: the hull's 0.09 m above water, no superstructure
  area: 0.009             # m^2, 0.100 m x 0.090 m
  drag_coefficient: 1.0
  height: 0.195           # m above the keel, the freeboard's middle
  gust_length: 1.701      # m, IEC 61400-1 Kaimal length 340.2 m at 1/200
bem:
  omega_min: 1.0          # rad/s; Capytaine 3.0 finite-depth Green function fails below kh ~ 0.15
  omega_max: 60.0         # rad/s
  n_omega: 120
  panel_size: 0.005       # m
  n_theta: 40
  database: spm.nc
