// Config files of every kind as a user writes them, loaded through their real loaders: what must be
// refused (a key given twice) is refused naming the file, the lines and the key path, whichever
// config kind and however deep the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/estimation/estimator_options.h"
#include "core/sim/scenario.h"
#include "tests/testing/error_of.h"

namespace aerosens {
namespace {

namespace fs = std::filesystem;
using ::aerosens::testing::ErrorOf;

const fs::path kConfigs = fs::path(AEROSENS_SOURCE_DIR) / "configs";

class ConfigFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aerosens_config_files_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // A scenario in dir_ whose files are the shipped ones, with `extra` appended.
  // clang-format off: the line numbers of the text in the comments
  std::string Scenario(const std::string& extra) {
    return "format_version: 1\n"  // 1
           "name: dup\n"          // 2
           "aircraft: " +
           (kConfigs / "aircraft" / "study_flying_wing.yaml").string() +
           "\n"  // 3
           "sensors: " +
           (kConfigs / "sensors" / "low_cost.yaml").string() +
           "\n"                                      // 4
           "sim:\n"                                  // 5
           "  duration_s: 10\n"                      // 6
           "wind:\n"                                 // 7
           "  profile:\n"                            // 8
           "    type: steady\n"                      // 9
           "    wind_ned_m_s: [5.0, 5.0, -1.0]\n" +  // 10
           extra;
  }
  // clang-format on

  fs::path dir_;
};

TEST_F(ConfigFilesTest, DuplicateKeyInAnEstimatorConfigNamesBothLines) {
  const fs::path p = Write("est.yaml",
                           "format_version: 1\n"      // 1
                           "ekf:\n"                   // 2
                           "  measurement_noise:\n"   // 3
                           "    gnss_vn_m_s: 0.3\n"   // 4
                           "    gnss_vn_m_s: 0.5\n"   // 5
                           "amae:\n"                  // 6
                           "  long_window_s: 20\n");  // 7
  EXPECT_EQ(ErrorOf([&] { LoadEstimatorOptions(p); }),
            p.string() +
                ":5: key 'ekf.measurement_noise.gnss_vn_m_s' appears twice (first at line 4); "
                "remove one of them");
  // A whole section twice: the second `ekf:` would have been ignored.
  const fs::path q = Write("est2.yaml",
                           "ekf:\n"                                      // 1
                           "  measurement_noise: {airspeed_m_s: 1}\n"    // 2
                           "name: x\n"                                   // 3
                           "ekf:\n"                                      // 4
                           "  measurement_noise: {airspeed_m_s: 2}\n");  // 5
  EXPECT_EQ(ErrorOf([&] { LoadEstimatorOptions(q); }),
            q.string() + ":4: key 'ekf' appears twice (first at line 1); remove one of them");
}

// The sim options' ranges have one owner (ValidateSimOptions and the parser share it): a value out
// of range is reported at its key's line, and the same key names it for options set in code.
TEST_F(ConfigFilesTest, SimOptionsOutOfRangeNameTheKeyInFileAndCode) {
  const fs::path high =
      Write("high.yaml", Scenario("").replace(Scenario("").find("  duration_s: 10\n"), 16,
                                              "  duration_s: 10\n  altitude_m: 12000\n"));
  EXPECT_EQ(ErrorOf([&] { LoadScenario(high); }),
            high.string() + ":7: key 'sim.altitude_m': value 12000 must be in [1, 10999] m");
  const fs::path late =
      Write("late.yaml", Scenario("").replace(Scenario("").find("  duration_s: 10\n"), 16,
                                              "  duration_s: 10\n  metrics_start_s: 10\n"));
  EXPECT_EQ(ErrorOf([&] { LoadScenario(late); }),
            late.string() +
                ":7: key 'sim.metrics_start_s': value 10 must be less than duration_s (10 s)");
  SimOptions o;
  o.dt_s = 0.05;
  EXPECT_EQ(ErrorOf([&] { ValidateSimOptions(o, "in code"); }),
            "in code: sim.dt_s: value 0.05 must be in [1e-6, 0.02] s");
}

TEST_F(ConfigFilesTest, DuplicateKeyInAScenarioNamesBothLines) {
  EXPECT_NO_THROW(LoadScenario(Write("ok.yaml", Scenario(""))));
  const fs::path top = Write("top.yaml", Scenario("sim:\n  duration_s: 20\n"));  // line 11
  EXPECT_EQ(ErrorOf([&] { LoadScenario(top); }),
            top.string() + ":11: key 'sim' appears twice (first at line 5); remove one of them");
  const fs::path nested = Write("nested.yaml", Scenario("  turbulence: {enabled: false}\n"
                                                        "  profile: {type: linear}\n"));  // 11, 12
  EXPECT_EQ(ErrorOf([&] { LoadScenario(nested); }),
            nested.string() +
                ":12: key 'wind.profile' appears twice (first at line 8); remove one of them");
  // Inside a list item (maneuvers[0]).
  const fs::path item = Write("item.yaml", Scenario("maneuvers:\n"              // 11
                                                    "  - type: heading_step\n"  // 12
                                                    "    start_s: 2\n"          // 13
                                                    "    start_s: 3\n"));       // 14
  EXPECT_EQ(ErrorOf([&] { LoadScenario(item); }),
            item.string() +
                ":14: key 'maneuvers[0].start_s' appears twice (first at line 13); remove one of "
                "them");
}

TEST_F(ConfigFilesTest, DuplicateKeyInAFileAScenarioPointsAtNamesThatFile) {
  const fs::path sensors =
      Write("sensors.yaml", "format_version: 1\nins:\n  rate_hz: 100\n  rate_hz: 50\n");
  std::string text = Scenario("");
  const std::string shipped = (kConfigs / "sensors" / "low_cost.yaml").string();
  text.replace(text.find(shipped), shipped.size(), "sensors.yaml");
  const fs::path scenario = Write("with_sensors.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadScenario(scenario); }),
            sensors.string() +
                ":4: key 'ins.rate_hz' appears twice (first at line 3); remove one of them");
}

TEST_F(ConfigFilesTest, DirectoryWhereAScenarioExpectsAFileNamesTheKeyAndLine) {
  // `aircraft: ../aircraft` and the like, for every path key of a scenario.
  fs::create_directories(dir_ / "aircraft");
  const std::string base = Scenario("");
  const struct {
    std::string key, replaced;
    int line;
  } cases[] = {
      {"aircraft", "aircraft: " + (kConfigs / "aircraft" / "study_flying_wing.yaml").string(), 3},
      {"sensors", "sensors: " + (kConfigs / "sensors" / "low_cost.yaml").string(), 4}};
  for (const auto& c : cases) {
    std::string text = base;
    text.replace(text.find(c.replaced), c.replaced.size(), c.key + ": ./aircraft/");
    const fs::path p = Write(c.key + "_dir.yaml", text);
    EXPECT_EQ(ErrorOf([&] { LoadScenario(p); }),
              p.string() + ":" + std::to_string(c.line) + ": key '" + c.key +
                  "': './aircraft/' is a directory (" + (dir_ / "aircraft/").string() +
                  "); expected a file")
        << c.key;
  }
  for (const std::string key : {"estimator", "estimator_aircraft"}) {
    const fs::path p = Write(key + "_dir.yaml", base + key + ": aircraft\n");  // line 11
    EXPECT_EQ(ErrorOf([&] { LoadScenario(p); }),
              p.string() + ":11: key '" + key + "': 'aircraft' is a directory (" +
                  (dir_ / "aircraft").string() + "); expected a file");
  }
}

TEST_F(ConfigFilesTest, DirectoryGivenAsAConfigFileIsAnInputError) {
  // On the command line (no key to name): the path itself.
  EXPECT_EQ(ErrorOf([&] { LoadScenario(dir_); }),
            dir_.string() + ": is a directory; expected a YAML file");
  EXPECT_EQ(ErrorOf([&] { LoadEstimatorOptions(dir_); }),
            dir_.string() + ": is a directory; expected a YAML file");
}

}  // namespace
}  // namespace aerosens
