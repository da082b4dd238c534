# The CRH2 vehicle on the smooth two-layer track with the full wheel-rail interaction (S1002
# wheels on 60E1 rails canted 1:40): the static-load and stability checks. Paths are relative to
# this file. Keys: docs/PARAMETERS.md.
vehicle: ../vehicles/crh2.yaml
track: ../tracks/ballasted_two_layer.yaml
wheel_profile: ../profiles/s1002_wheel.csv
rail_profile: ../profiles/uic60_rail.csv
speed_kmh: 100
duration_s: 1.0
dt_s: auto               # the largest step 1 ms / n within Zhai's limit (docs/PERFORMANCE.md)
lead_in_m: 5             # statistics after the start-up of the first 5 m
irregularity:
  type: none
solver:
  method: direct
  integrator: zhai
output:
  rate_hz: 1000
