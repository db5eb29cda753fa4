// The simulator options: JSON round trip, defaults for missing keys, one-line errors for
// unknown keys and bad values, the mechanism switches.
#include "sim/generator/simulator_options.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::sim {
namespace {

TEST(SimulatorOptionsTest, EveryMechanismButPinchAimIsOnByDefault) {
  const SimulatorOptions options;
  for (const std::string& name : MechanismNames()) {
    EXPECT_EQ(MechanismEnabled(options, name), name != "pinch_aim") << name;
  }
  const SimulatorOptions off = AllMechanismsOff();
  for (const std::string& name : MechanismNames()) EXPECT_FALSE(MechanismEnabled(off, name));
}

TEST(SimulatorOptionsTest, JsonRoundTrips) {
  SimulatorOptions options;
  options.synergy_timing.jitter = 0.03;
  options.synergy_timing.precision_closing[2] = ChannelWindow{0.1, 0.7};
  options.reach_variability.enabled = false;
  options.reach_variability.duration_cv = 0.12;
  options.reachable_sampling.max_draws = 12;
  options.pinch_aim.enabled = true;
  options.pinch_aim.finger_coupling = 0.25;
  options.power_aim.enabled = false;
  options.power_aim.open_thumb = true;
  options.pinch_clearance.enabled = false;
  options.pinch_spin.enabled = false;
  const nlohmann::json json = nlohmann::json::parse(SimulatorOptionsToJson(options).dump());
  EXPECT_EQ(SimulatorOptionsFromJson(json, "test"), options);
  EXPECT_EQ(SimulatorOptionsFromJson(nlohmann::json::object(), "test"), SimulatorOptions{});
  const SimulatorOptions partial = SimulatorOptionsFromJson(
      nlohmann::json::parse(R"({"reach_variability": {"enabled": false}})"), "test");
  EXPECT_FALSE(partial.reach_variability.enabled);
  EXPECT_EQ(partial.reach_variability.duration_cv, ReachVariabilityOptions{}.duration_cv);
  EXPECT_TRUE(partial.synergy_timing.enabled);
}

void ExpectError(const std::string& text, const std::string& fragment) {
  try {
    SimulatorOptionsFromJson(nlohmann::json::parse(text), "sim.json");
    FAIL() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(SimulatorOptionsTest, BadInputNamesTheKey) {
  ExpectError(R"({"servo_typo": {}})", "sim.json: unknown key 'servo_typo'");
  ExpectError(R"({"synergy_timing": {"jitter": 0.9}})", "sim.json.synergy_timing.jitter");
  ExpectError(R"({"synergy_timing": {"enabled": 1}})", "expected true or false");
  ExpectError(R"({"synergy_timing": {"preshape": [[0, 1]]}})", "expected 4 windows");
  ExpectError(R"({"reach_variability": {"bow": 1}})", "unknown key 'bow'");
  ExpectError(R"({"pinch_aim": {"finger_coupling": 1.5}})", "sim.json.pinch_aim.finger_coupling");
  ExpectError(R"({"pinch_aim": {"coupling": 0.1}})", "unknown key 'coupling'");
  ExpectError(R"([1, 2])", "expected a JSON object");
}

TEST(SimulatorOptionsTest, DisableListSwitchesMechanismsOff) {
  SimulatorOptions options;
  DisableMechanisms(&options, "synergy_timing,reachable_sampling");
  EXPECT_FALSE(options.synergy_timing.enabled);
  EXPECT_TRUE(options.reach_variability.enabled);
  EXPECT_FALSE(options.reachable_sampling.enabled);
  SimulatorOptions all;
  DisableMechanisms(&all, "all");
  EXPECT_EQ(all, AllMechanismsOff());
  EXPECT_THROW(DisableMechanisms(&options, "warp_drive"), InputError);
}

}  // namespace
}  // namespace nicobench::sim
