// Fuzz test of the CSV readers: thousands of seeded random mutations of every shipped CSV that
// Profile::load or TrackIrregularity::fromFile reads (byte flips, inserted characters and
// numbers, huge lines, truncation, duplicated, removed and swapped lines, swapped columns, lost
// headers, empty files). Each must end in success or in a ConfigError whose every problem names
// the file: never a crash, another exception type or a hang (a watchdog ends the process when
// one case runs longer than kHangLimit). VTD_FUZZ_SEED and VTD_FUZZ_CASES (per file) override
// the defaults, to search further.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/contact/profile.hpp"
#include "vehicle_track_dynamics/core/track/track_irregularity.hpp"

namespace vtd {
namespace {

const std::string kConfig = std::string(VTD_SOURCE_DIR) + "/config";
using Clock = std::chrono::steady_clock;
constexpr std::chrono::seconds kHangLimit{20};  // far above any case (< 50 ms under ASan)
constexpr std::chrono::milliseconds kSlowCase{1000};

std::string readAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void writeAll(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// Values a reader must treat with care: non-finite, out of the double range, subnormal, signed
// zero, hexadecimal, almost-numbers, separators and header fragments.
const std::vector<std::string> kTokens{"nan",
                                       "-nan",
                                       "NAN",
                                       "inf",
                                       "-inf",
                                       "infinity",
                                       "1e309",
                                       "-1e309",
                                       "1e-400",
                                       "4.9e-324",
                                       "-0",
                                       "0",
                                       "-0.0",
                                       "1e308",
                                       "-1e308",
                                       "0x1p-1074",
                                       "0x1.fffffffffffffp1023",
                                       "1.7976931348623157e308",
                                       "2e-308",
                                       "1e999999999",
                                       "99999999999999999999999999999",
                                       "",
                                       "1e",
                                       "--1",
                                       "+.",
                                       ".",
                                       "0x",
                                       "1,2",
                                       ",",
                                       "1 2",
                                       "#",
                                       "# units: m",
                                       "# units: km",
                                       "# profile: rail",
                                       "y_mm",
                                       "distance",
                                       "=",
                                       "\t",
                                       " 1 ",
                                       "1e-5",
                                       "-1e6",
                                       "1000",
                                       "0.5"};
const std::string kSpecialCharacters = std::string(",#\n\r\t .-+eE=:\"x_\x7f") + '\xff' + '\0';

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : random_(seed) {}

  // One to three mutations of `text`; `what` describes them for a failure message.
  std::string mutate(std::string text, std::string& what) {
    const int count = 1 + static_cast<int>(below(10) / 6);  // 1 (60 %), 2 (40 %)
    for (int i = 0; i < count + (below(20) == 0 ? 1 : 0); ++i) text = mutateOnce(text, what);
    return text;
  }

 private:
  std::size_t below(std::size_t n) { return n == 0 ? 0 : random_() % n; }
  const std::string& token() { return kTokens[below(kTokens.size())]; }

  std::string mutateOnce(std::string text, std::string& what) {
    std::vector<std::string> lines = splitLines(text);
    const std::size_t kind = below(16);
    what += " " + std::to_string(kind);
    switch (kind) {
      case 0:  // byte set to any value
        if (!text.empty()) text[below(text.size())] = static_cast<char>(below(256));
        return text;
      case 1:  // bit flip
        if (!text.empty()) text[below(text.size())] ^= static_cast<char>(1 << below(8));
        return text;
      case 2:  // special character inserted
        text.insert(below(text.size() + 1), 1,
                    kSpecialCharacters[below(kSpecialCharacters.size())]);
        return text;
      case 3:  // token inserted anywhere
        text.insert(below(text.size() + 1), token());
        return text;
      case 4:    // one field of one line replaced by a token
      case 5: {  // (twice as likely: it reaches the numeric checks)
        if (lines.empty()) return text;
        std::string& line = lines[below(lines.size())];
        std::vector<std::string> fields;
        std::stringstream split(line);
        for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
        if (fields.empty()) fields.emplace_back();
        fields[below(fields.size())] = token();
        line.clear();
        for (std::size_t f = 0; f < fields.size(); ++f) line += (f ? "," : "") + fields[f];
        return joinLines(lines);
      }
      case 6: {  // a huge line
        const std::string pieces[] = {"9", "1,", ",", "a", "-1e-3,"};
        const std::string& piece = pieces[below(5)];
        std::string huge;
        const std::size_t length = 1000 + below(200000);
        while (huge.size() < length) huge += piece;
        lines.insert(lines.begin() + below(lines.size() + 1), huge);
        return joinLines(lines);
      }
      case 7:  // truncated
        text.resize(below(text.size() + 1));
        return text;
      case 8:  // a line duplicated
        if (!lines.empty()) {
          const std::size_t at = below(lines.size());
          lines.insert(lines.begin() + below(lines.size() + 1), lines[at]);
        }
        return joinLines(lines);
      case 9:  // a line removed
        if (!lines.empty()) lines.erase(lines.begin() + below(lines.size()));
        return joinLines(lines);
      case 10:  // two lines swapped
        if (!lines.empty()) std::swap(lines[below(lines.size())], lines[below(lines.size())]);
        return joinLines(lines);
      case 11: {  // two columns swapped on every line
        const std::size_t a = below(5), b = below(5);
        for (std::string& line : lines) {
          std::vector<std::string> fields;
          std::stringstream split(line);
          for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
          if (a >= fields.size() || b >= fields.size()) continue;
          std::swap(fields[a], fields[b]);
          line.clear();
          for (std::size_t f = 0; f < fields.size(); ++f) line += (f ? "," : "") + fields[f];
        }
        return joinLines(lines);
      }
      case 12:  // the header lost: every comment line, or the first line that is not one
        if (below(2) == 0) {
          std::vector<std::string> kept;
          for (const std::string& line : lines) {
            if (line.empty() || line[0] != '#') kept.push_back(line);
          }
          return joinLines(kept);
        }
        for (std::size_t i = 0; i < lines.size(); ++i) {
          if (!lines[i].empty() && lines[i][0] != '#') {
            lines.erase(lines.begin() + i);
            break;
          }
        }
        return joinLines(lines);
      case 13:  // empty, or only blank and comment lines
        return below(2) == 0 ? std::string() : std::string("\n# units: mm\n\n# x\n");
      case 14:  // the rows reversed (a profile may decrease; a distance may not)
        std::reverse(lines.begin() + static_cast<long>(std::min<std::size_t>(lines.size(), 10)),
                     lines.end());
        return joinLines(lines);
      default: {  // a unit or a name changed in the header
        const std::string from[] = {"mm", "m\n", "distance", "profile: ", "y_"};
        const std::string to[] = {"m", "km\n", "distanse", "profile: rail", "z_"};
        const std::size_t which = below(5);
        const std::size_t at = text.find(from[which]);
        if (at != std::string::npos) text.replace(at, from[which].size(), to[which]);
        return text;
      }
    }
  }

  std::mt19937_64 random_;
};

struct Target {
  std::string file;
  // Loads a file and checks that what it accepted is usable: finite at a few points.
  std::function<void(const std::string& path)> load;
};

void expectFinite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw std::runtime_error("accepted file gives a non-finite " + what);
}

void loadProfile(const std::string& path, ProfileKind kind) {
  const Profile profile = Profile::load(path, kind);
  for (const double y : {profile.minY(), 0.5 * (profile.minY() + profile.maxY()), profile.maxY(),
                         0.0, -0.02, 0.02}) {
    const ProfileSample s = profile.sample(y);
    expectFinite(s.height_m + s.slope + s.second_derivative, "profile sample");
  }
}

void loadMeasured(const std::string& path) {
  const TrackIrregularity irregularity = TrackIrregularity::fromFile(path, 0.0);
  for (const double x : {0.0, 0.3, 1.0, 17.0, 150.0, 1e6}) {
    const IrregularitySample s = irregularity.at(x);
    expectFinite(
        s.left_vertical_m + s.right_lateral_m + s.left_lateral_slope + s.right_vertical_slope,
        "irregularity sample");
  }
}

std::uint64_t environmentNumber(const char* name, std::uint64_t fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::strtoull(text, nullptr, 10) : fallback;
}

TEST(CsvFuzz, MutatedShippedFilesLoadOrFailWithAConfigErrorNamingTheFile) {
  const std::vector<Target> targets{
      {kConfig + "/profiles/s1002_wheel.csv",
       [](const std::string& path) { loadProfile(path, ProfileKind::kWheel); }},
      {kConfig + "/profiles/uic60_rail.csv",
       [](const std::string& path) { loadProfile(path, ProfileKind::kRail); }},
      {kConfig + "/irregularities/example_measured_synthetic.csv", loadMeasured}};
  const std::uint64_t seed = environmentNumber("VTD_FUZZ_SEED", 20240611);
  const std::uint64_t cases_per_file = environmentNumber("VTD_FUZZ_CASES", 2000);
  const std::string path = ::testing::TempDir() + "csv_fuzz_case.csv";
  std::vector<std::string> originals;
  for (const Target& target : targets) {
    originals.push_back(readAll(target.file));
    ASSERT_FALSE(originals.back().empty()) << target.file;
    writeAll(path, originals.back());
    ASSERT_NO_THROW(target.load(path)) << target.file << " itself must load";
  }

  // The watchdog: a case that hangs cannot be stopped from inside, so the process ends, naming
  // the case.
  std::atomic<long long> case_started_ns{-1};
  std::atomic<long> current_case{0};
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    while (!finished) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const long long started = case_started_ns;
      const long long now = Clock::now().time_since_epoch().count();
      if (started >= 0 && std::chrono::nanoseconds(now - started) > kHangLimit) {
        std::fprintf(stderr, "CsvFuzz: case %ld (seed %llu) runs longer than %lld s; input in %s\n",
                     current_case.load(), static_cast<unsigned long long>(seed),
                     static_cast<long long>(kHangLimit.count()), path.c_str());
        std::_Exit(1);
      }
    }
  });

  long cases = 0, accepted = 0, rejected = 0, failures = 0;
  Clock::duration slowest{0};
  const Clock::time_point start = Clock::now();
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::string& original = originals[t];
    Mutator mutator(seed + t);
    for (std::uint64_t i = 0; i < cases_per_file; ++i) {
      std::string what;
      const std::string input = mutator.mutate(original, what);
      writeAll(path, input);
      std::string failure;
      const Clock::time_point case_start = Clock::now();
      current_case = cases;
      case_started_ns = case_start.time_since_epoch().count();
      try {
        targets[t].load(path);
        ++accepted;
      } catch (const ConfigError& error) {
        ++rejected;
        if (error.problems().empty()) failure = "ConfigError without problems";
        for (const std::string& problem : error.problems()) {
          if (problem.rfind(path, 0) != 0) failure = "a problem does not name the file: " + problem;
        }
      } catch (const std::exception& error) {
        failure = std::string("exception ") + typeid(error).name() + ": " + error.what();
      } catch (...) {
        failure = "an exception not derived from std::exception";
      }
      case_started_ns = -1;
      const Clock::duration took = Clock::now() - case_start;
      slowest = std::max(slowest, took);
      if (took > kSlowCase && failure.empty()) failure = "slow case";
      if (!failure.empty() && ++failures <= 5) {
        const std::string kept =
            ::testing::TempDir() + "csv_fuzz_failure_" + std::to_string(cases) + ".csv";
        writeAll(kept, input);
        ADD_FAILURE() << targets[t].file << ", case " << i << " (seed " << seed + t << ", mutations"
                      << what << "): " << failure << "; input kept in " << kept;
      }
      ++cases;
    }
  }
  finished = true;
  watchdog.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf(
      "CsvFuzz: %ld cases (seed %llu) in %.2f s: %ld accepted, %ld rejected, %ld failed; "
      "slowest case %.1f ms\n",
      cases, static_cast<unsigned long long>(seed), seconds, accepted, rejected, failures,
      std::chrono::duration<double, std::milli>(slowest).count());
  EXPECT_EQ(failures, 0);
  // Both outcomes are common, so the mutations reach the readers' checks and what follows them.
  EXPECT_GT(accepted, cases / 20);
  EXPECT_GT(rejected, cases / 20);
}

}  // namespace
}  // namespace vtd
