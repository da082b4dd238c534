#include "vehicle_track_dynamics/tools/csv_writer.hpp"

#include <cerrno>
#include <cstring>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

const char* sideName(int side) { return side == 0 ? "L" : "R"; }

}  // namespace

std::vector<std::string> SimulationCsvWriter::columns() {
  std::vector<std::string> names = {"time_s", "distance_m"};
  for (int w = 1; w <= vehicle_dof::kWheelsets; ++w) {
    const std::string ws = "ws" + std::to_string(w) + "_";
    for (const char* quantity : {"y_m", "z_m", "roll_rad", "yaw_rad"})
      names.push_back(ws + quantity);
  }
  for (const char* prefix : {"Q_", "P_", "rail_y_", "rail_z_", "start_Q_", "start_P_"}) {
    for (int w = 1; w <= vehicle_dof::kWheelsets; ++w) {
      for (int side = 0; side < 2; ++side) {
        const bool force = prefix[0] == 'Q' || prefix[0] == 'P' || prefix[0] == 's';
        names.push_back(prefix + std::to_string(w) + sideName(side) + (force ? "_N" : "_m"));
      }
    }
  }
  for (const char* name : {"carbody_ay_mps2", "carbody_az_mps2", "iterations", "residual"}) {
    names.push_back(name);
  }
  return names;
}

SimulationCsvWriter::SimulationCsvWriter(const std::string& path) : path_(path), buffer_(1 << 20) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw Error("cannot open CSV '" + path + "' for writing: " + std::strerror(errno));
  }
  std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
  const std::vector<std::string> names = columns();
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::fprintf(file_, "%s%s", i == 0 ? "" : ",", names[i].c_str());
  }
  std::fputc('\n', file_);
}

SimulationCsvWriter::~SimulationCsvWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; the caller's close() reports errors.
  }
}

void SimulationCsvWriter::write(const Simulation& simulation, const SimulationState& state) {
  if (file_ == nullptr) throw Error("CSV '" + path_ + "' is closed");
  namespace dof = vehicle_dof;
  const VehicleState& v = state.vehicle;
  std::fprintf(file_, "%.6f,%.6f", v.time_s, simulation.distance(state));
  for (int w = 0; w < dof::kWheelsets; ++w) {
    const int body = dof::wheelsetBody(w);
    std::fprintf(file_, ",%.9g,%.9g,%.9g,%.9g", v.x(dof::index(body, dof::kLateral)),
                 v.x(dof::index(body, dof::kVertical)), v.x(dof::index(body, dof::kRoll)),
                 v.x(dof::index(body, dof::kYaw)));
  }
  for (int i = 0; i < kWheels; ++i)
    std::fprintf(file_, ",%.9g", state.contacts[i].lateral_force_n());
  for (int i = 0; i < kWheels; ++i)
    std::fprintf(file_, ",%.9g", state.contacts[i].vertical_force_n());
  for (int i = 0; i < kWheels; ++i) {
    std::fprintf(file_, ",%.9g", simulation.railAtWheel(state, i).lateral_m);
  }
  for (int i = 0; i < kWheels; ++i) {
    std::fprintf(file_, ",%.9g", simulation.railAtWheel(state, i).vertical_m);
  }
  for (int i = 0; i < kWheels; ++i) std::fprintf(file_, ",%.9g", state.start[lateralChannel(i)]);
  for (int i = 0; i < kWheels; ++i) std::fprintf(file_, ",%.9g", state.start[verticalChannel(i)]);
  std::fprintf(file_, ",%.9g,%.9g,%d,%.3g\n", v.a(dof::index(dof::kCarBody, dof::kLateral)),
               v.a(dof::index(dof::kCarBody, dof::kVertical)), state.evaluations,
               state.residual.value);
}

void SimulationCsvWriter::close() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw Error("cannot write CSV '" + path_ + "'");
}

}  // namespace vtd
