# Short CI variant of paper_random_200kmh.yaml: the same model and solver, 0.6 s with a 5 m lead-in.
# Paper Sec. 5.2, Figs. 18-23, Tables 5-6: CRH2 at 200 km/h over random irregularity. The
# paper's Beijing-Tianjin measurement is not available; a sample of the Chinese high-speed
# spectrum (TB/T 3352-2014) over 2-200 m stands in for it, with cross level and gauge.
# Paths are relative to this file. Keys: docs/PARAMETERS.md.
vehicle: ../vehicles/crh2.yaml
track: ../tracks/ballasted_two_layer.yaml
wheel_profile: ../profiles/s1002_wheel.csv
rail_profile: ../profiles/uic60_rail.csv
speed_kmh: 200
duration_s: 0.6
dt_s: 1.0e-5
lead_in_m: 5
irregularity:
  type: psd
  spectrum: china_high_speed
  seed: 2017
  min_wavelength_m: 2
  max_wavelength_m: 200
  rail_differences: true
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
