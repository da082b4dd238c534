// csv_columns: prints the columns of simulate's CSV (name, format, unit) as JSON, the text of
// src/vehicle_track_dynamics/analysis/csv_columns.json that bag_to_csv reads.
#include <iostream>

#include "vehicle_track_dynamics/tools/csv_writer.hpp"

int main() {
  std::cout << vtd::csvColumnsJson();
  return std::cout.good() ? 0 : 1;
}
