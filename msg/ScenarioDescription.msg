# What a run was made from: published latched on `scenario` by the simulator node and written
# once at the start of every bag the package writes (<namespace>/scenario). No numbers of its
# own: the values and their units are the scenario's keys (docs/PARAMETERS.md).

# The scenario after overrides (simulate --set, the node's private parameters) as YAML, the
# model files' paths made absolute: loading it with no overrides gives the same scenario.
string yaml

# The model files the scenario names, in this order: vehicle, track, wheel_profile,
# rail_profile, then irregularity.file when irregularity.type is file. The arrays are parallel.
string[] file_keys     # the scenario key naming the file
string[] file_names    # the path the loader read (absolute)
string[] file_sha256   # SHA-256 of the file's bytes, 64 lowercase hex digits

# The build that ran it: package.xml's version and `git describe --always --dirty` of the
# source tree when the build was configured ("unknown" without git or outside a checkout).
string package_version
string git_commit
