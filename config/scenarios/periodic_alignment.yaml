# The ROS node's default scenario: the paper's periodic alignment (Sec. 5.1: CRH2 at 100 km/h,
# 0.5 A (1 - cos 2 pi x / lambda) with A = 10 mm, lambda = 50 m, on both rails) for live running:
# the automatic time step and direct coupling, whose answers stay within 25 N of the paper's
# configuration (docs/PERFORMANCE.md, "The time step"). paper_periodic_alignment.yaml keeps the
# paper's dt = 1e-5 s and its wlse iteration as the reproduction.
# Paths are relative to this file. Keys: docs/PARAMETERS.md.
vehicle: ../vehicles/crh2.yaml
track: ../tracks/ballasted_two_layer.yaml
wheel_profile: ../profiles/s1002_wheel.csv
rail_profile: ../profiles/uic60_rail.csv
speed_kmh: 100
duration_s: 60
dt_s: auto
lead_in_m: 50
irregularity:
  type: periodic
  lateral_amplitude_m: 0.010
  vertical_amplitude_m: 0.0
  wavelength_m: 50
solver:
  method: direct
  integrator: zhai
output:
  rate_hz: 1000
