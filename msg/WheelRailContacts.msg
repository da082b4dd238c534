# The eight wheel-rail contacts at one simulation instant.
Header header                  # stamp = simulation time; frame_id = "track"
float64 friction_coefficient   # wheel-rail friction coefficient of this step (1; live parameter mu)
WheelRailContact[] contacts    # 8 entries: wheelset 1 left, wheelset 1 right, wheelset 2 left, ...
