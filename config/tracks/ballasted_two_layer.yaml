# Two-layer ballasted track of Wang, Zhang, Ouyang (2017), Table 2 (their source: Chen G, PhD
# thesis, Southwest Jiaotong University, 2000). 60 kg/m rail.
# Every entry is "<value> <unit>"; the loader converts to SI. Readings of the OCR-damaged table
# (damping units, the rail half distance) are listed in docs/MODEL.md ("Table 2 readings").
# Fastener values are per rail seat; subgrade values are per sleeper end (under one rail seat).
name: ballasted_two_layer

rail:
  mass_per_length: 60.64 kg/m
  youngs_modulus: 2.059e11 N/m^2
  shear_modulus: 7.92e10 N/m^2
  density: 7860 kg/m^3
  vertical_bending_area_moment: 3.22e-5 m^4   # I_ry, about the horizontal axis
  lateral_bending_area_moment: 5.24e-6 m^4    # I_rz, about the vertical axis
  polar_area_moment: 3.74e-5 m^4              # I_r0
  torsion_constant: 2.47e-6 m^4               # I_rt (printed "m^4/rad")
  head_above_twist_centre: 9.453e-2 m         # h_r
  foot_below_twist_centre: 8.147e-2 m         # a
  fastener_half_spacing: 7.5e-2 m             # b
  half_distance_between_rails: 0.755 m        # d (printed "7.55e-2 m")

sleeper:
  mass: 237.0 kg
  spacing: 0.545 m
  length: 2.5 m
  roll_inertia: 123.4375 kg m^2               # m_s l_s^2 / 12, not in Table 2

fastener:                                     # per rail seat
  lateral_stiffness: 1.47e4 kN/m
  lateral_damping: 26 kN s/m                  # printed "kN s/rad"
  vertical_stiffness: 7.8e4 kN/m
  vertical_damping: 50 kN s/m                 # printed "kN s/rad"

subgrade:                                     # per sleeper end
  lateral_stiffness: 5.0e4 kN/m
  lateral_damping: 40 kN s/m                  # printed "kN s/rad"
  vertical_stiffness: 5.12e4 kN/m
  vertical_damping: 20.298 kN s/m             # printed "kN s/rad"

gauge: 1.435 m
rail_inclination: 0.025 1                     # 1:40

wheel_rail:
  poisson_ratio: 0.3 1
  friction_coefficient: 0.35 1
  branch_blend_gap: 0.5e-6 m                  # epsilon, not in the paper (docs/MODEL.md)

model:
  modes_per_direction: 100                    # K
  sleepers_in_window: 100                     # N_s: window of 101 bays = 55.045 m
