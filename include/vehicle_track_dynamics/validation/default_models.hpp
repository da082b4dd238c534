// The default models of the package built from the shipped files: the CRH2 vehicle, the
// ballasted two-layer track and the tabulated S1002 / 60E1 geometry. Shared by tests,
// benchmarks and reports so that each builds the (1-2 s) geometry table once.
#pragma once

#include <memory>
#include <string>

#include "vehicle_track_dynamics/core/contact/wheel_rail_contact.hpp"

namespace vtd {

struct DefaultModels {
  VehicleModel vehicle;
  TrackModel track;
  WheelRailGeometry geometry;
  ContactTable table;  ///< of `geometry`, so DefaultModels is neither copied nor moved
  /// Loads config/ under `package_dir`.
  explicit DefaultModels(const std::string& package_dir);
  DefaultModels(const DefaultModels&) = delete;
  DefaultModels& operator=(const DefaultModels&) = delete;
};

}  // namespace vtd
