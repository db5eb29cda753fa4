#include "sim/generator/simulator_options.h"

#include <set>
#include <sstream>

#include "core/common/check.h"
#include "core/common/input_file.h"

namespace nicobench::sim {
namespace {

using Json = nlohmann::json;

// Reads one object's keys: each getter consumes a key; Finish rejects the rest.
class Reader {
 public:
  Reader(const Json& json, std::string where) : json_(json), where_(std::move(where)) {
    NB_THROW_UNLESS(json.is_object(), where_ << ": expected a JSON object, got " << json.dump());
  }

  void Bool(const char* key, bool* value) {
    if (!Take(key)) return;
    const Json& v = json_.at(key);
    NB_THROW_UNLESS(v.is_boolean(), Where(key) << ": expected true or false, got " << v.dump());
    *value = v.get<bool>();
  }

  void Number(const char* key, double lo, double hi, double* value) {
    if (!Take(key)) return;
    const Json& v = json_.at(key);
    NB_THROW_UNLESS(v.is_number() && v.get<double>() >= lo && v.get<double>() <= hi,
                    Where(key) << ": expected a number in [" << lo << ", " << hi << "], got "
                               << v.dump());
    *value = v.get<double>();
  }

  void Timing(const char* key, ChannelTiming* timing) {
    if (!Take(key)) return;
    const Json& v = json_.at(key);
    bool ok = v.is_array() && v.size() == kSynergyChannelCount;
    for (std::size_t c = 0; ok && c < v.size(); ++c) {
      const Json& w = v[c];
      ok = w.is_array() && w.size() == 2 && w[0].is_number() && w[1].is_number() &&
           w[0].get<double>() >= 0.0 && w[0].get<double>() < w[1].get<double>() &&
           w[1].get<double>() <= 1.0;
      if (ok) (*timing)[c] = ChannelWindow{w[0].get<double>(), w[1].get<double>()};
    }
    NB_THROW_UNLESS(ok, Where(key) << ": expected 4 windows [onset, end] with 0 <= onset < end"
                                      " <= 1 (thumb rotation, thumb curl, index, fingers), got "
                                   << v.dump());
  }

  const Json* Object(const char* key) {
    if (!Take(key)) return nullptr;
    return &json_.at(key);
  }

  std::string Where(const char* key) const { return where_ + "." + key; }

  void Finish() const {
    for (auto it = json_.begin(); it != json_.end(); ++it) {
      NB_THROW_UNLESS(taken_.count(it.key()) > 0,
                      where_ << ": unknown key '" << it.key() << "'");
    }
  }

 private:
  bool Take(const char* key) {
    if (!json_.contains(key)) return false;
    taken_.insert(key);
    return true;
  }

  const Json& json_;
  std::string where_;
  std::set<std::string> taken_;
};

nlohmann::ordered_json TimingJson(const ChannelTiming& timing) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const ChannelWindow& w : timing) j.push_back({w.onset, w.end});
  return j;
}

bool* Switch(SimulatorOptions* options, std::string_view name) {
  if (name == "learned_ik") return &options->learned_ik.enabled;
  if (name == "servo") return &options->servo.enabled;
  if (name == "sensor") return &options->sensor.enabled;
  if (name == "power_aim") return &options->power_aim.enabled;
  if (name == "pinch_aim") return &options->pinch_aim.enabled;
  if (name == "pinch_clearance") return &options->pinch_clearance.enabled;
  if (name == "pinch_spin") return &options->pinch_spin.enabled;
  if (name == "synergy_timing") return &options->synergy_timing.enabled;
  if (name == "reach_variability") return &options->reach_variability.enabled;
  if (name == "reachable_sampling") return &options->reachable_sampling.enabled;
  return nullptr;
}

}  // namespace

const std::vector<std::string>& MechanismNames() {
  static const std::vector<std::string> kNames = {
      "learned_ik",         "servo",     "synergy_timing", "reach_variability", "sensor",
      "reachable_sampling", "power_aim", "pinch_aim",      "pinch_clearance",   "pinch_spin"};
  return kNames;
}

void SetMechanismEnabled(SimulatorOptions* options, std::string_view name, bool enabled,
                         const std::string& source) {
  bool* on = Switch(options, name);
  if (on == nullptr) {
    std::ostringstream names;
    for (const std::string& n : MechanismNames()) names << (names.tellp() > 0 ? ", " : "") << n;
    NB_THROW_UNLESS(false,
                    source << ": expected one of " << names.str() << ", got '" << name << "'");
  }
  *on = enabled;
}

bool MechanismEnabled(const SimulatorOptions& options, std::string_view name) {
  SimulatorOptions copy = options;
  bool* on = Switch(&copy, name);
  NB_DEMAND(on != nullptr);
  return *on;
}

IkMethod IkMethodOf(const SimulatorOptions& options) {
  return options.learned_ik.enabled ? IkMethod::kNetwork : IkMethod::kDls;
}

SimulatorOptions AllMechanismsOff() {
  SimulatorOptions options;
  for (const std::string& name : MechanismNames()) SetMechanismEnabled(&options, name, false);
  return options;
}

void DisableMechanisms(SimulatorOptions* options, const std::string& list,
                       const std::string& source) {
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) continue;
    if (name == "all") {
      *options = AllMechanismsOff();
      continue;
    }
    SetMechanismEnabled(options, name, false, source);
  }
}

nlohmann::ordered_json SimulatorOptionsToJson(const SimulatorOptions& o) {
  nlohmann::ordered_json j;
  j["learned_ik"] = {{"enabled", o.learned_ik.enabled}};
  j["servo"] = {{"enabled", o.servo.enabled}};
  j["sensor"] = {{"enabled", o.sensor.enabled}};
  j["power_aim"] = {{"enabled", o.power_aim.enabled}, {"open_thumb", o.power_aim.open_thumb}};
  j["pinch_aim"] = {{"enabled", o.pinch_aim.enabled},
                    {"finger_coupling", o.pinch_aim.finger_coupling}};
  j["pinch_clearance"] = {{"enabled", o.pinch_clearance.enabled}};
  j["pinch_spin"] = {{"enabled", o.pinch_spin.enabled}};
  const SynergyTimingOptions& s = o.synergy_timing;
  j["synergy_timing"] = {{"enabled", s.enabled},
                         {"preshape", TimingJson(s.preshape)},
                         {"power_closing", TimingJson(s.power_closing)},
                         {"precision_closing", TimingJson(s.precision_closing)},
                         {"jitter", s.jitter},
                         {"stop_on_contact", s.stop_on_contact},
                         {"contact_squeeze_deg", s.contact_squeeze_deg}};
  const ReachVariabilityOptions& r = o.reach_variability;
  j["reach_variability"] = {{"enabled", r.enabled},
                            {"bow_ratio_sd", r.bow_ratio_sd},
                            {"bow_ratio_max", r.bow_ratio_max},
                            {"duration_cv", r.duration_cv},
                            {"swivel_sd_rad", r.swivel_sd_rad}};
  const ReachableSamplingOptions& m = o.reachable_sampling;
  j["reachable_sampling"] = {{"enabled", m.enabled}, {"max_draws", m.max_draws}};
  return j;
}

SimulatorOptions SimulatorOptionsFromJson(const nlohmann::json& json, const std::string& source,
                                          const SimulatorOptions& base) {
  SimulatorOptions o = base;
  Reader root(json, source);
  for (const char* name : {"learned_ik", "servo", "sensor", "pinch_clearance", "pinch_spin"}) {
    if (const Json* node = root.Object(name)) {
      Reader r(*node, root.Where(name));
      r.Bool("enabled", Switch(&o, name));
      r.Finish();
    }
  }
  if (const Json* node = root.Object("power_aim")) {
    Reader r(*node, root.Where("power_aim"));
    r.Bool("enabled", &o.power_aim.enabled);
    r.Bool("open_thumb", &o.power_aim.open_thumb);
    r.Finish();
  }
  if (const Json* node = root.Object("pinch_aim")) {
    Reader r(*node, root.Where("pinch_aim"));
    r.Bool("enabled", &o.pinch_aim.enabled);
    r.Number("finger_coupling", 0.0, 1.0, &o.pinch_aim.finger_coupling);
    r.Finish();
  }
  if (const Json* node = root.Object("synergy_timing")) {
    Reader r(*node, root.Where("synergy_timing"));
    SynergyTimingOptions& s = o.synergy_timing;
    r.Bool("enabled", &s.enabled);
    r.Timing("preshape", &s.preshape);
    r.Timing("power_closing", &s.power_closing);
    r.Timing("precision_closing", &s.precision_closing);
    r.Number("jitter", 0.0, 0.2, &s.jitter);
    r.Bool("stop_on_contact", &s.stop_on_contact);
    r.Number("contact_squeeze_deg", 0.0, 60.0, &s.contact_squeeze_deg);
    r.Finish();
  }
  if (const Json* node = root.Object("reach_variability")) {
    Reader r(*node, root.Where("reach_variability"));
    ReachVariabilityOptions& v = o.reach_variability;
    r.Bool("enabled", &v.enabled);
    r.Number("bow_ratio_sd", 0.0, 0.2, &v.bow_ratio_sd);
    r.Number("bow_ratio_max", 0.0, 0.3, &v.bow_ratio_max);
    r.Number("duration_cv", 0.0, 0.3, &v.duration_cv);
    r.Number("swivel_sd_rad", 0.0, 0.5, &v.swivel_sd_rad);
    r.Finish();
  }
  if (const Json* node = root.Object("reachable_sampling")) {
    Reader r(*node, root.Where("reachable_sampling"));
    ReachableSamplingOptions& m = o.reachable_sampling;
    r.Bool("enabled", &m.enabled);
    double draws = m.max_draws;
    r.Number("max_draws", 1, 10000, &draws);
    NB_THROW_UNLESS(draws == static_cast<int>(draws),
                    r.Where("max_draws") << ": expected an integer, got " << draws);
    m.max_draws = static_cast<int>(draws);
    r.Finish();
  }
  root.Finish();
  return o;
}

SimulatorOptions LoadSimulatorOptions(const std::string& path) {
  const std::string text = ReadInputFile(path, "a simulator options file (JSON)");
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& e) {
    NB_THROW_UNLESS(false, path << ": expected JSON (" << e.what() << ")");
  }
  return SimulatorOptionsFromJson(json, path);
}

}  // namespace nicobench::sim
