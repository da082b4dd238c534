#include "vehicle_track_dynamics/validation/default_models.hpp"

namespace vtd {

DefaultModels::DefaultModels(const std::string& package_dir)
    : vehicle(loadVehicleParameters(package_dir + "/config/vehicles/crh2.yaml")),
      track(loadTrackParameters(package_dir + "/config/tracks/ballasted_two_layer.yaml")),
      geometry(Profile::load(package_dir + "/config/profiles/s1002_wheel.csv", ProfileKind::kWheel),
               Profile::load(package_dir + "/config/profiles/uic60_rail.csv", ProfileKind::kRail),
               wheelRailPairSettings(vehicle.parameters(), track.parameters())),
      table(ContactTable::cached(geometry, defaultTableCacheDirectory())) {}

}  // namespace vtd
