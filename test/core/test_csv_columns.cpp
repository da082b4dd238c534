// The checked-in column list of simulate's CSV (read by bag_to_csv) equals the C++ table.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "vehicle_track_dynamics/tools/csv_writer.hpp"

namespace vtd {
namespace {

const std::string kFile =
    std::string(VTD_SOURCE_DIR) + "/src/vehicle_track_dynamics/analysis/csv_columns.json";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CsvColumns, CheckedInFileIsTheTable) {
  EXPECT_EQ(readFile(kFile), csvColumnsJson())
      << kFile << " differs from columnTable() in src/tools/csv_writer.cpp; regenerate it with\n"
      << "  build/devel/lib/vehicle_track_dynamics/csv_columns > "
         "src/vehicle_track_dynamics/analysis/csv_columns.json";
}

TEST(CsvColumns, JsonListsTheWriterColumnsInOrder) {
  const nlohmann::json parsed = nlohmann::json::parse(csvColumnsJson());
  const std::vector<std::string> names = SimulationCsvWriter::columns();
  ASSERT_EQ(parsed.at("columns").size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(parsed.at("columns")[i].at("name"), names[i]);
  }
}

TEST(CsvColumns, UnitsComeFromTheNameSuffix) {
  std::map<std::string, CsvColumnSpec> byName;
  for (const CsvColumnSpec& spec : csvColumnSpecs()) byName[spec.name] = spec;
  const std::map<std::string, std::string> expected = {
      {"time_s", "s"},     {"distance_m", "m"},  {"ws1_roll_rad", "rad"},
      {"Q_1L_N", "N"},     {"rail_z_4R_m", "m"}, {"carbody_az_mps2", "m/s^2"},
      {"iterations", "1"}, {"residual", "1"}};
  for (const auto& [name, unit] : expected) {
    ASSERT_EQ(byName.count(name), 1u) << name;
    EXPECT_EQ(byName.at(name).unit, unit) << name;
  }
  EXPECT_EQ(byName.at("time_s").format, "%.6f");
  EXPECT_EQ(byName.at("iterations").format, "%.0f");
}

}  // namespace
}  // namespace vtd
