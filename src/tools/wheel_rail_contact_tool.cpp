#include "vehicle_track_dynamics/tools/wheel_rail_contact_tool.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/common/exit_code.hpp"
#include "vehicle_track_dynamics/core/contact/contact_geometry.hpp"
#include "vehicle_track_dynamics/core/contact/hertz_normal_force.hpp"
#include "vehicle_track_dynamics/core/contact/profile.hpp"
#include "vehicle_track_dynamics/core/contact/rigid_wheelset_contact.hpp"
#include "vehicle_track_dynamics/core/contact/wheel_rail_contact.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/track/track_parameters.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_parameters.hpp"

// The package's source directory (set by the CMake); the default profiles live under it.
#ifndef VTD_PACKAGE_DIR
#define VTD_PACKAGE_DIR "."
#endif

namespace vtd::tools {
namespace {

constexpr const char* kProgram = "wheel_rail_contact";

// Longest geometry sweep accepted: guards against a typo in --y-step filling the disk.
constexpr long kMaxGeometryRows = 1000000;

enum class Command { kGeometry, kQuasistatic };

const char* commandName(Command command) {
  return command == Command::kGeometry ? "geometry" : "quasistatic";
}

struct Options {
  std::string wheel_file = VTD_PACKAGE_DIR "/config/profiles/s1002_wheel.csv";
  std::string rail_file = VTD_PACKAGE_DIR "/config/profiles/uic60_rail.csv";
  double gauge_m = 1.435;
  double back_to_back_m = 1.360;
  double nominal_wheel_radius_m = 0.43;
  double rail_inclination = 0.025;
  double rail_twist_centre_depth_m = 0.09453;
  std::string output_file;  // empty: the output stream
  bool pretty = false;
  // geometry
  double lateral_range_m = 0.012;
  double lateral_step_m = 1e-4;
  bool conicity = false;
  // quasistatic
  double lateral_m = 0.0;
  double yaw_rad = 0.0;
  double wheel_load_n = 50168.0;
  double speed_mps = 27.78;
  double friction_coefficient = 0.35;
};

/// A bad command line: the message names the option and the value.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One command-line option: its target in Options, the text for --help and, for numbers, the
/// valid range (lower bound open or closed, upper bound closed).
struct OptionSpec {
  const char* name;
  const char* metavar;  // nullptr for a flag
  const char* help;
  double* number = nullptr;
  std::string* text = nullptr;
  bool* flag = nullptr;
  double lower = 0.0;
  bool lower_open = false;
  double upper = 0.0;
};

OptionSpec numberOption(const char* name, const char* metavar, const char* help, double& target,
                        double lower, bool lower_open, double upper) {
  OptionSpec spec{name, metavar, help};
  spec.number = &target;
  spec.lower = lower;
  spec.lower_open = lower_open;
  spec.upper = upper;
  return spec;
}

OptionSpec textOption(const char* name, const char* metavar, const char* help,
                      std::string& target) {
  OptionSpec spec{name, metavar, help};
  spec.text = &target;
  return spec;
}

OptionSpec flagOption(const char* name, const char* help, bool& target) {
  OptionSpec spec{name, nullptr, help};
  spec.flag = &target;
  return spec;
}

std::vector<OptionSpec> commonOptions(Options& o) {
  return {
      textOption("--wheel", "FILE", "wheel profile CSV", o.wheel_file),
      textOption("--rail", "FILE", "rail profile CSV (un-canted)", o.rail_file),
      numberOption("--gauge", "M", "track gauge, measured 14 mm below the rail top (m)", o.gauge_m,
                   0.5, true, 2.5),
      numberOption("--back-to-back", "M", "distance between the flange backs (m)", o.back_to_back_m,
                   0.4, true, 2.5),
      numberOption("--r0", "M", "nominal rolling radius at the taping line (m)",
                   o.nominal_wheel_radius_m, 0.1, true, 1.0),
      numberOption("--cant", "SLOPE", "rail inclination as a slope (1:40 = 0.025)",
                   o.rail_inclination, -0.1, false, 0.1),
      numberOption("--twist-centre-depth", "M",
                   "depth of the rail's twist centre below its top (m)",
                   o.rail_twist_centre_depth_m, 0.0, true, 0.3),
      textOption("--output", "FILE", "write the output to FILE (default: stdout)", o.output_file),
      flagOption("--pretty", "aligned table instead of CSV", o.pretty),
  };
}

std::vector<OptionSpec> geometryOptions(Options& o) {
  return {
      numberOption("--y-max", "M", "largest lateral wheelset displacement of the sweep (m)",
                   o.lateral_range_m, 0.0, false, 0.03),
      numberOption("--y-step", "M", "step of the lateral displacement (m)", o.lateral_step_m, 0.0,
                   true, 0.03),
      flagOption("--conicity", "print the equivalent conicity (EN 15302) for amplitudes 1..10 mm",
                 o.conicity),
  };
}

std::vector<OptionSpec> quasistaticOptions(Options& o) {
  return {
      numberOption("--y", "M", "lateral wheelset displacement, positive to the left (m)",
                   o.lateral_m, -0.03, false, 0.03),
      numberOption("--yaw", "RAD", "wheelset yaw angle (rad)", o.yaw_rad, -0.05, false, 0.05),
      numberOption("--load", "N", "vertical load per wheel (N)", o.wheel_load_n, 0.0, true, 1e6),
      numberOption("--speed", "V", "running speed (m/s)", o.speed_mps, 0.0, true, 200.0),
      numberOption("--mu", "MU", "wheel-rail friction coefficient", o.friction_coefficient, 0.0,
                   false, 1.0),
  };
}

std::vector<OptionSpec> optionsOf(Command command, Options& o) {
  std::vector<OptionSpec> specs = commonOptions(o);
  const std::vector<OptionSpec> own =
      command == Command::kGeometry ? geometryOptions(o) : quasistaticOptions(o);
  specs.insert(specs.end(), own.begin(), own.end());
  return specs;
}

std::string formatNumber(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string defaultText(const OptionSpec& spec) {
  if (spec.number) return formatNumber("%g", *spec.number);
  if (spec.text) return *spec.text;  // empty for --output: its help names the default
  return "off";
}

// Lists the options with their defaults (taken from a default-constructed Options).
void printOptionList(std::ostream& out, const std::vector<OptionSpec>& specs) {
  for (const OptionSpec& spec : specs) {
    std::string left = std::string("  ") + spec.name;
    if (spec.metavar) left += std::string(" ") + spec.metavar;
    if (left.size() < 28) left.resize(28, ' ');
    std::string line = left + spec.help;
    const std::string default_value = defaultText(spec);
    if (!default_value.empty()) {
      const std::string note = "(default: " + default_value + ")";
      // Long defaults (file paths) go on a line of their own to stay within 100 columns.
      line +=
          line.size() + 1 + note.size() <= 100 ? " " + note : "\n" + std::string(30, ' ') + note;
    }
    out << line << "\n";
  }
}

// Prints a comma-separated column list wrapped below 100 characters, each line indented.
void printColumns(std::ostream& out, const char* columns) {
  const std::string indent = "    ";
  std::string line = indent;
  std::string name;
  for (const char* c = columns;; ++c) {
    if (*c != ',' && *c != '\0') {
      name += *c;
      continue;
    }
    if (*c == ',') name += ',';
    if (line.size() + name.size() > 96 && line.size() > indent.size()) {
      out << line << "\n";
      line = indent;
    }
    line += name;
    name.clear();
    if (*c == '\0') break;
  }
  out << line << "\n";
}

const char* const kGeometryColumns =
    "y_ws_m,roll_ws_rad,left_rolling_radius_m,right_rolling_radius_m,delta_r_m,"
    "left_contact_angle_rad,right_contact_angle_rad,left_contact_y_rail_m,right_contact_y_rail_m,"
    "left_contact_y_wheel_m,right_contact_y_wheel_m";
const char* const kConicityColumns = "amplitude_m,equivalent_conicity";
const char* const kQuasistaticColumns =
    "side,contact_y_rail_m,contact_angle_rad,rolling_radius_m,normal_force_N,creep_long,creep_lat,"
    "creep_spin_per_m,Fx_N,Fy_N,Mz_Nm,semi_axis_a_m,semi_axis_b_m,Q_N,P_N";

void printGeometryHelp(std::ostream& out) {
  out << "wheel_rail_contact geometry [options]\n"
         "  Rigid contact of the wheelset on undisplaced rails for lateral displacements y from\n"
         "  -y_max to +y_max: roll, rolling radii, their difference (left - right), contact\n"
         "  angles and the contact points' lateral coordinates on the rail and wheel profiles.\n"
         "  Columns:\n";
  printColumns(out, kGeometryColumns);
  out << "  With --conicity, the equivalent conicity for amplitudes 1..10 mm, columns:\n";
  printColumns(out, kConicityColumns);
}

void printQuasistaticHelp(std::ostream& out) {
  out << "wheel_rail_contact quasistatic [options]\n"
         "  One wheelset rolling at --speed with spin speed/r0 at lateral shift --y and yaw\n"
         "  --yaw; roll and height from the rigid contact geometry; each wheel carries the\n"
         "  vertical force --load (normal force adjusted until P equals it, creep forces\n"
         "  included). Hertz normal law of Zhai, Hertz ellipse, FASTSIM creep forces.\n"
         "  Columns (one row per wheel; Fx, Fy, Mz in the contact frame, Q, P in the track\n"
         "  frame, all on the wheel):\n";
  printColumns(out, kQuasistaticColumns);
}

void printUsage(std::ostream& out) {
  Options defaults;
  out << "usage: wheel_rail_contact geometry [options]\n"
         "       wheel_rail_contact quasistatic [options]\n"
         "       wheel_rail_contact [geometry | quasistatic] --help\n"
         "Contact geometry and quasi-static contact forces of one wheelset on straight track.\n"
         "SI units throughout (m, rad, N, m/s). Output: CSV on stdout (or --output FILE).\n\n";
  printGeometryHelp(out);
  out << "\n";
  printQuasistaticHelp(out);
  out << "\noptions of both subcommands:\n";
  printOptionList(out, commonOptions(defaults));
  out << "  --help                    this text\n";
  out << "options of geometry:\n";
  printOptionList(out, geometryOptions(defaults));
  out << "options of quasistatic:\n";
  printOptionList(out, quasistaticOptions(defaults));
}

void printCommandUsage(std::ostream& out, Command command) {
  Options defaults;
  out << "usage: ";
  if (command == Command::kGeometry) {
    printGeometryHelp(out);
  } else {
    printQuasistaticHelp(out);
  }
  out << "options:\n";
  printOptionList(out, optionsOf(command, defaults));
  out << "  --help                    this text\n";
}

double parseNumber(const OptionSpec& spec, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE ||
      !std::isfinite(value)) {
    throw UsageError(std::string("invalid value '") + text + "' for " + spec.name +
                     ": not a finite number");
  }
  const bool below = spec.lower_open ? value <= spec.lower : value < spec.lower;
  if (below || value > spec.upper) {
    throw UsageError(std::string("invalid value '") + text + "' for " + spec.name +
                     ": must be in " + (spec.lower_open ? "(" : "[") +
                     formatNumber("%g", spec.lower) + ", " + formatNumber("%g", spec.upper) + "]");
  }
  return value;
}

/// Fills `options` from argv[first..argc). Returns false when --help was asked for.
bool parseOptions(int argc, char** argv, int first, Command command, Options& options) {
  const std::vector<OptionSpec> specs = optionsOf(command, options);
  // The values as typed, so that the consistency checks below quote the user's text.
  std::map<std::string, std::string> typed;
  auto shown = [&](const char* name, double value) {
    const auto it = typed.find(name);
    return it != typed.end() ? it->second : formatNumber("%g", value);
  };
  for (int i = first; i < argc; ++i) {
    std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") return false;
    // Accept both "--name value" and "--name=value".
    std::string inline_value;
    bool has_inline_value = false;
    const std::size_t equals = argument.find('=');
    if (argument.rfind("--", 0) == 0 && equals != std::string::npos) {
      inline_value = argument.substr(equals + 1);
      argument = argument.substr(0, equals);
      has_inline_value = true;
    }
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const OptionSpec& s) { return argument == s.name; });
    if (spec == specs.end()) {
      throw UsageError("unknown option '" + argument + "'");
    }
    if (spec->flag) {
      if (has_inline_value) {
        throw UsageError(std::string("option ") + spec->name + " takes no value (got '" +
                         inline_value + "')");
      }
      *spec->flag = true;
      continue;
    }
    std::string value;
    if (has_inline_value) {
      value = inline_value;
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      throw UsageError(std::string("option ") + spec->name + " needs a value (" + spec->metavar +
                       ")");
    }
    typed[spec->name] = value;
    if (spec->number) {
      *spec->number = parseNumber(*spec, value);
    } else {
      if (value.empty()) {
        throw UsageError(std::string("invalid value '' for ") + spec->name + ": empty");
      }
      *spec->text = value;
    }
  }
  if (options.back_to_back_m >= options.gauge_m) {
    throw UsageError("invalid value '" + shown("--back-to-back", options.back_to_back_m) +
                     "' for --back-to-back: must be less than --gauge (" +
                     shown("--gauge", options.gauge_m) + ")");
  }
  if (command == Command::kGeometry &&
      options.lateral_range_m / options.lateral_step_m > 0.5 * kMaxGeometryRows) {
    throw UsageError("invalid value '" + shown("--y-step", options.lateral_step_m) +
                     "' for --y-step: more than " + std::to_string(kMaxGeometryRows) +
                     " rows for --y-max " + shown("--y-max", options.lateral_range_m));
  }
  return true;
}

/// A result table: a header and rows of numbers or words.
using Cell = std::variant<double, std::string>;
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;
};

std::vector<std::string> splitColumns(const char* columns) {
  std::vector<std::string> names;
  std::string name;
  for (const char* c = columns; *c; ++c) {
    if (*c == ',') {
      names.push_back(name);
      name.clear();
    } else {
      name += *c;
    }
  }
  names.push_back(name);
  return names;
}

std::string cellText(const Cell& cell, const char* pattern) {
  if (const double* value = std::get_if<double>(&cell)) {
    // Print -0 as 0: symmetric sweeps would otherwise show both signs at the centre.
    return formatNumber(pattern, *value == 0.0 ? 0.0 : *value);
  }
  return std::get<std::string>(cell);
}

void writeCsv(const Table& table, std::ostream& out) {
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    out << (c ? "," : "") << table.header[c];
  }
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << cellText(row[c], "%.10g");
    out << "\n";
  }
}

void writePretty(const Table& table, std::ostream& out) {
  std::vector<std::vector<std::string>> texts;
  std::vector<std::size_t> widths;
  for (const std::string& name : table.header) widths.push_back(name.size());
  for (const auto& row : table.rows) {
    texts.emplace_back();
    for (std::size_t c = 0; c < row.size(); ++c) {
      texts.back().push_back(cellText(row[c], "%.6g"));
      widths[c] = std::max(widths[c], texts.back().back().size());
    }
  }
  auto writeLine = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      out << (c ? "  " : "") << std::string(widths[c] - cells[c].size(), ' ') << cells[c];
    }
    out << "\n";
  };
  writeLine(table.header);
  for (const auto& row : texts) writeLine(row);
}

WheelRailPairSettings pairSettings(const Options& o) {
  WheelRailPairSettings settings;
  settings.nominal_wheel_radius_m = o.nominal_wheel_radius_m;
  settings.back_to_back_m = o.back_to_back_m;
  settings.gauge_m = o.gauge_m;
  settings.rail_inclination = o.rail_inclination;
  settings.rail_twist_centre_depth_m = o.rail_twist_centre_depth_m;
  return settings;
}

/// Lateral displacements of the sweep. When y_max is a whole number of steps the grid is built
/// from integers so that y = 0 is exact and the grid is symmetric.
std::vector<double> lateralGrid(double range_m, double step_m) {
  std::vector<double> grid;
  const double steps_per_side = range_m / step_m;
  const double whole = std::round(steps_per_side);
  if (std::abs(steps_per_side - whole) < 1e-9 * std::max(1.0, whole)) {
    const long n = static_cast<long>(whole);
    for (long i = -n; i <= n; ++i) grid.push_back(static_cast<double>(i) * step_m);
  } else {
    const long n = static_cast<long>(std::floor(2.0 * steps_per_side + 1e-9));
    for (long i = 0; i <= n; ++i) grid.push_back(-range_m + static_cast<double>(i) * step_m);
  }
  return grid;
}

void requireContact(const RigidWheelsetContact& contact) {
  if (!std::isfinite(contact.left.vertical_gap_m) || !std::isfinite(contact.right.vertical_gap_m)) {
    throw ModelError(
        "no rigid contact at lateral displacement y = " + formatNumber("%g", contact.lateral_m) +
        " m: a wheel has no rail under it (reduce --y-max or --y)");
  }
}

Table geometryTable(const WheelRailGeometry& geometry, const Options& o) {
  Table table;
  if (o.conicity) {
    table.header = splitColumns(kConicityColumns);
    for (int amplitude_mm = 1; amplitude_mm <= 10; ++amplitude_mm) {
      const double amplitude_m = 1e-3 * amplitude_mm;
      table.rows.push_back({amplitude_m, equivalentConicity(geometry, amplitude_m)});
    }
    return table;
  }
  table.header = splitColumns(kGeometryColumns);
  for (const double y : lateralGrid(o.lateral_range_m, o.lateral_step_m)) {
    const RigidWheelsetContact contact = solveRigidWheelset(geometry, y);
    requireContact(contact);
    table.rows.push_back({y, contact.roll_rad, contact.left.rolling_radius_m,
                          contact.right.rolling_radius_m, contact.rollingRadiusDifference(),
                          contact.left.contact_angle_rad, contact.right.contact_angle_rad,
                          contact.left.rail_profile_y_m, contact.right.rail_profile_y_m,
                          contact.left.wheel_profile_y_m, contact.right.wheel_profile_y_m});
  }
  return table;
}

/// The wheel's contact with the normal force set so that the vertical force on the wheel, P,
/// equals `wheel_load_n`. P = N n_z plus the creep forces' vertical part, which depends on N
/// itself, so N is corrected by the residual over n_z until P matches to 1e-9 (2-4 passes).
WheelContact contactCarryingLoad(const WheelRailContactModel& model, WheelSide side,
                                 const WheelRailContactModel::WheelKinematics& kinematics,
                                 const ContactGeometry& rigid, double wheel_load_n,
                                 double hertz_constant) {
  const double normal_z = rigid.normal.z();
  if (!(normal_z > 0.0)) {
    throw ModelError("contact normal without vertical component at y = " +
                     formatNumber("%g", kinematics.pose.lateral_m) + " m");
  }
  double normal_force = wheel_load_n / normal_z;
  constexpr int kMaxIterations = 50;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    // Eq. (22) inverted: the normal compression G N^(2/3) is the vertical penetration times n_z.
    const double penetration = hertz_constant * std::cbrt(normal_force * normal_force) / normal_z;
    WheelContact contact;
    try {
      contact = model.wheelContact(side, kinematics, rigid.vertical_gap_m, penetration);
    } catch (const ModelError& error) {
      throw ModelError(std::string(side == WheelSide::kLeft ? "left" : "right") +
                       " wheel at y = " + formatNumber("%g", kinematics.pose.lateral_m) +
                       " m, yaw = " + formatNumber("%g", kinematics.pose.yaw_rad) +
                       " rad (contact angle " + formatNumber("%.3f", rigid.contact_angle_rad) +
                       " rad): " + error.what());
    }
    const double residual = wheel_load_n - contact.vertical_force_n();
    if (std::abs(residual) <= 1e-9 * wheel_load_n) return contact;
    normal_force += residual / normal_z;
    if (!(normal_force > 0.0)) break;
  }
  throw ModelError(std::string("no normal force makes the ") +
                   (side == WheelSide::kLeft ? "left" : "right") + " wheel carry the load " +
                   formatNumber("%g", wheel_load_n) +
                   " N (the creep forces' vertical part outweighs it at this contact angle)");
}

Table quasistaticTable(const WheelRailGeometry& geometry, const Options& o) {
  VehicleParameters vehicle_parameters;
  vehicle_parameters.nominal_wheel_radius_m = o.nominal_wheel_radius_m;
  TrackParameters track_parameters;
  track_parameters.gauge_m = o.gauge_m;
  track_parameters.rail_inclination = o.rail_inclination;
  track_parameters.rail.head_above_twist_centre_m = o.rail_twist_centre_depth_m;
  track_parameters.friction_coefficient = o.friction_coefficient;
  const VehicleModel vehicle(vehicle_parameters);
  const TrackModel track(track_parameters);
  WheelRailContactSettings settings;
  settings.friction_coefficient = o.friction_coefficient;
  // One pose: the online search is exact and cheap enough.
  const WheelRailContactModel model(vehicle, track, geometry, settings);

  const RigidWheelsetContact rigid = solveRigidWheelset(geometry, o.lateral_m, o.yaw_rad);
  requireContact(rigid);
  WheelRailContactModel::WheelKinematics kinematics;
  kinematics.pose.lateral_m = o.lateral_m;
  kinematics.pose.vertical_m = rigid.vertical_m;
  kinematics.pose.roll_rad = rigid.roll_rad;
  kinematics.pose.yaw_rad = o.yaw_rad;
  kinematics.velocity_mps = Eigen::Vector3d(o.speed_mps, 0.0, 0.0);
  const double cr = std::cos(rigid.roll_rad), sr = std::sin(rigid.roll_rad);
  const double cy = std::cos(o.yaw_rad), sy = std::sin(o.yaw_rad);
  const Eigen::Vector3d axle(-sy * cr, cy * cr, sr);
  kinematics.angular_velocity_radps = (o.speed_mps / o.nominal_wheel_radius_m) * axle;
  kinematics.speed_mps = o.speed_mps;

  const double hertz_constant = hertzConstant(o.nominal_wheel_radius_m);
  Table table;
  table.header = splitColumns(kQuasistaticColumns);
  for (const WheelSide side : {WheelSide::kLeft, WheelSide::kRight}) {
    const ContactGeometry& rigid_contact = side == WheelSide::kLeft ? rigid.left : rigid.right;
    const WheelContact c =
        contactCarryingLoad(model, side, kinematics, rigid_contact, o.wheel_load_n, hertz_constant);
    table.rows.push_back(
        {std::string(side == WheelSide::kLeft ? "left" : "right"), c.geometry.rail_profile_y_m,
         c.geometry.contact_angle_rad, c.geometry.rolling_radius_m, c.normal_force_n,
         c.creepages.longitudinal, c.creepages.lateral, c.creepages.spin_per_m,
         c.creep_forces.longitudinal_n, c.creep_forces.lateral_n, c.creep_forces.spin_moment_nm,
         c.ellipse.a_m, c.ellipse.b_m, c.lateral_force_n(), c.vertical_force_n()});
  }
  return table;
}

}  // namespace

int runWheelRailContactTool(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 2) {
    err << kProgram << ": missing subcommand (geometry or quasistatic); see '" << kProgram
        << " --help'\n";
    return kExitBadInput;
  }
  const std::string subcommand = argv[1];
  if (subcommand == "--help" || subcommand == "-h") {
    printUsage(out);
    return kExitOk;
  }
  Command command;
  if (subcommand == "geometry") {
    command = Command::kGeometry;
  } else if (subcommand == "quasistatic") {
    command = Command::kQuasistatic;
  } else {
    err << kProgram << ": unknown subcommand '" << subcommand
        << "' (expected geometry or quasistatic); see '" << kProgram << " --help'\n";
    return kExitBadInput;
  }
  const std::string prefix = std::string(kProgram) + " " + commandName(command) + ": ";

  Options options;
  try {
    if (!parseOptions(argc, argv, 2, command, options)) {
      printCommandUsage(out, command);
      return kExitOk;
    }
  } catch (const UsageError& error) {
    err << prefix << error.what() << "\nsee '" << kProgram << " " << commandName(command)
        << " --help'\n";
    return kExitBadInput;
  }

  // Set-up: the profiles and the geometry; then the table is computed and written (a failure
  // there is a failed run, exit_code.hpp).
  RunPhase phase = RunPhase::kSetUp;
  try {
    const WheelRailGeometry geometry(Profile::load(options.wheel_file, ProfileKind::kWheel),
                                     Profile::load(options.rail_file, ProfileKind::kRail),
                                     pairSettings(options));
    phase = RunPhase::kRunning;
    const Table table = command == Command::kGeometry ? geometryTable(geometry, options)
                                                      : quasistaticTable(geometry, options);
    std::ofstream file;
    if (!options.output_file.empty()) {
      file.open(options.output_file);
      if (!file) {  // a bad path is bad input, though it is found only now
        err << prefix << "cannot open '" << options.output_file << "' for --output\n";
        return kExitBadInput;
      }
    }
    std::ostream& sink = options.output_file.empty() ? out : file;
    if (options.pretty) {
      writePretty(table, sink);
    } else {
      writeCsv(table, sink);
    }
    sink.flush();
    if (!sink) {
      err << prefix << "writing the output failed"
          << (options.output_file.empty() ? "" : " ('" + options.output_file + "')") << "\n";
      return kExitFailed;
    }
    return kExitOk;
  } catch (const std::exception& error) {
    // ConfigError (profiles) and ModelError (geometry, contact) carry their context.
    err << prefix << error.what() << "\n";
    return exitCodeOf(error, phase);
  }
}

}  // namespace vtd::tools
