// The simulator's mechanisms, one switch (and its parameters) each, all on by default:
//
//   learned_ik          the actions' IK is the learned network (off: exact DLS IK)
//   servo               NICO's Dynamixel arm servos (off: the ideal joint-space P law)
//   synergy_timing      asynchronous hand synergy channels, digits stopping on contact
//   reach_variability   lateral path bows, per-trial duration, elbow swivel
//   sensor              encoder quantisation, noise and filtered velocities in the log
//   reachable_sampling  object poses drawn from where the arm can grasp them
//   power_aim           a power grasp aims the object's site in the palm for the spin
//                       the palm takes (off: the palm aimed for the planned spin); its
//                       `open_thumb` part (off by default, see the member below) lays
//                       the pre-shape's thumb into the palm plane for an object wider
//                       than the open hand's thumb clearance
//   pinch_aim           a precision grasp aims its pinch point (not the palm) at the
//                       object, for the palm's spin, the other fingers following the
//                       index by motion enslaving (off: the palm aimed for the planned
//                       spin, other fingers curled); the one mechanism off by default
//                       (see the member below)
//   pinch_clearance     a precision grasp's palm tilt keeps the hand above the table top
//                       (off: any reachable tilt)
//   pinch_spin          a precision grasp of an object with a long axis chooses the palm's
//                       spin about its normal from that axis and the approach holds it
//                       (off: the spin left to the IK)
//
// Every mechanism switched off gives back the simulator without it; all off is the
// original simulator (the same frames for the same seed). The options are written as
// JSON into the dataset's `simulator_options` attribute and read from a file by
// `nicobench generate --simulator FILE` and the reproduce config's `simulator` key:
//
//   {"synergy_timing": {"enabled": true, "jitter": 0.05},
//    "reach_variability": {"enabled": false},
//    "reachable_sampling": {"enabled": true}}
//
// Keys left out keep their defaults; unknown keys and out-of-range values are errors.
// The parameters' sources are tabulated in sim/README.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "sim/control/ik_solver.h"
#include "sim/control/pinch_posture.h"
#include "sim/control/reach_variability.h"
#include "sim/control/synergy_timing.h"

namespace nicobench::sim {

struct ReachableSamplingOptions {
  bool enabled = true;
  // Object positions tried per attempt: rejection sampling of the object region with
  // the trial's own IK pre-check (grasp, waypoints), before any physics.
  int max_draws = 60;

  bool operator==(const ReachableSamplingOptions&) const = default;
};

struct PowerAimOptions {
  bool enabled = true;
  // Off by default: the thumb laid into the palm plane makes the power pre-shape of the
  // wide objects the flat hand of Push, and the H-SOM's grasp purity, the paper's headline
  // figure (97.2 %), fell from 97.5 to 94.5 % (sim/README.md, power_aim).
  bool open_thumb = false;

  bool operator==(const PowerAimOptions&) const = default;
};

// A mechanism whose parameters live with its component (WorldOptions, SensorModelOptions,
// the IK network's training options): only its switch is here.
struct MechanismSwitch {
  bool enabled = true;
  bool operator==(const MechanismSwitch&) const = default;
};

struct SimulatorOptions {
  MechanismSwitch learned_ik;
  MechanismSwitch servo;
  MechanismSwitch sensor;
  PowerAimOptions power_aim;
  // Off by default: its (nearly) extended middle and pinky fingers make the precision hand
  // look like the power pre-shape's open hand during the reach, and the H-SOM's grasp
  // purity, the paper's headline figure (97.2 %), falls from 97.5 to 91.0 % (sim/README.md,
  // pinch_aim).
  PinchAimOptions pinch_aim;
  // Grasp planning rejects a precision grasp's palm tilt when, at the planned grasp
  // configuration, some part of the arriving or closed hand lies below the table top
  // (sim/world/hand_clearance.h, sim/README.md).
  MechanismSwitch pinch_clearance;
  // Grasp planning turns a precision grasp's palm about its normal so an elongated
  // object's long axis lies across the fingers or along them, and the move to the grasp
  // holds that spin (sim/world/grasp_spin.h, sim/README.md).
  MechanismSwitch pinch_spin;
  SynergyTimingOptions synergy_timing;
  ReachVariabilityOptions reach_variability;
  ReachableSamplingOptions reachable_sampling;

  bool operator==(const SimulatorOptions&) const = default;
};

// The mechanism names, in the order above (for --disable and the ablation).
const std::vector<std::string>& MechanismNames();

// Switches one mechanism on or off.
// @throws InputError "<source>: expected one of ..., got '<name>'" for an unknown name.
void SetMechanismEnabled(SimulatorOptions* options, std::string_view name, bool enabled,
                         const std::string& source = "disable");
bool MechanismEnabled(const SimulatorOptions& options, std::string_view name);

// The actions' IK: kNetwork when learned_ik is on, else kDls.
IkMethod IkMethodOf(const SimulatorOptions& options);

// Every mechanism off: the original simulator.
SimulatorOptions AllMechanismsOff();

// Applies a comma-separated list of mechanism names to switch off ("" does nothing).
void DisableMechanisms(SimulatorOptions* options, const std::string& list,
                       const std::string& source = "disable");

nlohmann::ordered_json SimulatorOptionsToJson(const SimulatorOptions& options);

// Overrides `base` with the keys of `json` (an object). `source` names the file or key
// in error messages. @throws InputError on unknown keys, wrong types or ranges.
SimulatorOptions SimulatorOptionsFromJson(const nlohmann::json& json, const std::string& source,
                                          const SimulatorOptions& base = {});

// Reads a JSON file. @throws InputError naming the file.
SimulatorOptions LoadSimulatorOptions(const std::string& path);

}  // namespace nicobench::sim
