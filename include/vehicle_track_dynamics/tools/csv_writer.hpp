// One CSV row per output sample of a run: SI units, REP-103 axes, the column names of
// docs/ARCHITECTURE.md ("simulate outputs"). Streams to disk through a fixed buffer: memory does
// not grow with the run.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/coupling/output_sink.hpp"
#include "vehicle_track_dynamics/core/coupling/simulation.hpp"

namespace vtd {

/// One column of simulate's CSV as other tools see it: name, printf format of its value, unit.
struct CsvColumnSpec {
  std::string name;
  std::string format;
  std::string unit;  ///< SI unit from the name's suffix (`_N`: N, `_mps2`: m/s^2); "1" if none
};

/// The columns of SimulationCsvWriter in order, from the table that writes them.
std::vector<CsvColumnSpec> csvColumnSpecs();

/// csvColumnSpecs() as the JSON text checked in as
/// src/vehicle_track_dynamics/analysis/csv_columns.json (read by bag_to_csv), one column a line.
std::string csvColumnsJson();

class SimulationCsvWriter final : public OutputSink {
 public:
  /// Opens `path` and writes the header; throws vtd::Error naming the path if it cannot.
  explicit SimulationCsvWriter(const std::string& path);
  ~SimulationCsvWriter() override;
  SimulationCsvWriter(const SimulationCsvWriter&) = delete;
  SimulationCsvWriter& operator=(const SimulationCsvWriter&) = delete;

  static std::vector<std::string> columns();

  void write(const Simulation& simulation, const SimulationState& state);
  /// write() (the CSV has no pace columns).
  void write(const Simulation& simulation, const SimulationState& state, const Pace&) override {
    write(simulation, state);
  }
  /// Flushes and closes; idempotent. Throws vtd::Error if the data could not be written.
  void close() override;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
};

}  // namespace vtd
