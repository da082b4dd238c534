#include "vehicle_track_dynamics/validation/table_check.hpp"

#include "vehicle_track_dynamics/core/contact/rigid_wheelset_contact.hpp"

#include <algorithm>
#include <cmath>

namespace vtd::validation {

TableAgreement compareTableWithOnlineSearch(const ContactTable& table) {
  const WheelRailGeometry& geometry = table.geometry();
  TableAgreement result;
  int from_table = 0;
  for (double y = -0.012; y <= 0.012; y += 0.00017) {
    const RigidWheelsetContact rigid = solveRigidWheelset(geometry, y);
    for (const double roll : {-2e-3, -0.3e-3, 0.0, 0.45e-3, 1.7e-3}) {
      for (const double yaw : {0.0, 2e-3}) {
        WheelsetPose pose;
        pose.lateral_m = y;
        pose.roll_rad = rigid.roll_rad + roll;
        pose.vertical_m = rigid.vertical_m - 40e-6;
        pose.yaw_rad = yaw;
        RailPose rail;
        rail.lateral_m = 0.2e-3;
        rail.vertical_m = -0.6e-3;
        rail.roll_rad = -1e-3;
        for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
          const ContactGeometry online = geometry.solve(side, pose, rail);
          const ContactGeometry fast = table.lookup(side, pose, rail);
          ++result.lookups;
          from_table += fast.from_table;
          result.worst_position_m =
              std::max({result.worst_position_m,
                        (online.wheel_point_m - fast.wheel_point_m).cwiseAbs().maxCoeff(),
                        (online.rail_point_m - fast.rail_point_m).cwiseAbs().maxCoeff()});
          result.worst_gap_m =
              std::max(result.worst_gap_m, std::abs(online.vertical_gap_m - fast.vertical_gap_m));
          result.worst_relative_angle =
              std::max(result.worst_relative_angle,
                       std::abs(online.contact_angle_rad - fast.contact_angle_rad) /
                           std::max(std::abs(online.contact_angle_rad), 1e-2));
          result.worst_relative_radius = std::max(
              result.worst_relative_radius,
              std::abs(online.rolling_radius_m - fast.rolling_radius_m) / online.rolling_radius_m);
        }
      }
    }
  }
  result.table_share = static_cast<double>(from_table) / result.lookups;
  return result;
}

}  // namespace vtd::validation
