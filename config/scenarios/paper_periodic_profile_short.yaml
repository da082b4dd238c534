# Short CI variant of paper_periodic_profile.yaml: the same model and solver, 0.6 s with a 5 m lead-in.
# Paper Sec. 5.1, Figs. 12-14 and 16, Table 4: CRH2 at 100 km/h over a periodic profile
# irregularity 0.5 A (1 - cos 2 pi x / lambda) with A = -10 mm (a dip), lambda = 50 m, both rails.
# 27.2 s is the paper's run (2.72 million steps of 1e-5 s, from the totals of Table 3).
# Paths are relative to this file. Keys: docs/PARAMETERS.md.
vehicle: ../vehicles/crh2.yaml
track: ../tracks/ballasted_two_layer.yaml
wheel_profile: ../profiles/s1002_wheel.csv
rail_profile: ../profiles/uic60_rail.csv
speed_kmh: 100
duration_s: 0.6
dt_s: 1.0e-5
lead_in_m: 5
irregularity:
  type: periodic
  lateral_amplitude_m: 0.0
  vertical_amplitude_m: -0.010
  wavelength_m: 50
solver:
  method: wlse
  integrator: zhai
  relaxation: 0.3
  tolerance: 1.0e-5
  criterion: paper
  max_iterations: 200
  predictor:
    order: 3
    forgetting_factor: 0.999  # the paper: "usually 0.99"; 0.999 by the study of docs/MODEL.md 7.1
output:
  rate_hz: 1000
