# TLSPAR: 1/100-scale spar floating-wind platform on one tether (Ma et al. 2016),
# physics.md section 6.2. The paper gives only diameters 0.07/0.25 m, spar height 1.19 m and
# draft 1.09 m. Our shape (as physics.md suggests): a 0.07 m column from the keel up to
# 0.9747 m, then a 0.25 m section up to the top of the spar at 1.19 m, piercing the waterline.
# The step height 0.9747 m (not 0.975) makes rho g V0 - m g = 14.72 N, the stated pretension.
# The 0.75 m tower above the spar is dry; its mass and inertia are in 'mass'/'pitch_inertia'.
name: tlspar
description: "1/100 tension-leg spar (TLSPAR) on one tether (Ma et al. 2016), model scale"
sections:
  - {diameter: 0.07, height: 0.9747}
  - {diameter: 0.25, height: 0.2153}
draft: 1.09               # m
mass: 7.91                # kg
pitch_inertia: 2.28       # kg m^2, about the CoG
cog_height: 0.62          # m, L2
water_depth: 2.79         # m
tether:
  length: 1.70            # m
  pretension: 14.71       # N
  # Our choice: EA = 5e4 N, EA/L1 = 2.9e4 N/m, 61x the heave hydrostatic stiffness 481 N/m.
  axial_stiffness: 50000.0
  axial_damping_ratio: 0.05
  diameter: 0.002
  mass_per_length: 0.02
  drag_coefficient: 1.2
  segments: 10
damping:
  model: linear
  pitch_ratio: 0.03       # decay test: about 3 % of critical
  surge_ratio: 0.05
  heave_ratio: 0.02
  hull_drag_coefficient: 1.0
actuators:
  tensioner_stroke: 0.01  # m: +-0.01 m changes T0 by +-4.8 N (33 %)
  tensioner_rate: 0.1
  tensioner_time_constant: 0.05
  damper_max: 1.0         # N m s/rad (critical pitch damping 2 J w1 is of order 10)
  damper_time_constant: 0.02
windage:                  # our choice (the paper gives only the tower's height): the tower a
  # 0.04 m cylinder from the spar's top (1.19 m) to 1.94 m above the keel, a rotor of
  # NREL's 5 MW turbine at 1/100 scale (126 m -> 1.26 m) as a thrust disc at the tower top
  area: 0.03              # m^2, 0.04 m x 0.75 m
  drag_coefficient: 1.0
  height: 1.565           # m above the keel
  rotor_diameter: 1.26    # m
  thrust_coefficient: 0.75
  hub_height: 1.94        # m above the keel (0.85 m above the water: 85 m at full scale)
  gust_length: 3.402      # m, IEC 61400-1 Kaimal length 340.2 m at 1/100
bem:
  omega_min: 0.4          # rad/s; Capytaine 3.0 finite depth fails below kh ~ 0.15
  omega_max: 30.0
  n_omega: 120
  panel_size: 0.01
  n_theta: 40
  database: tlspar.nc
