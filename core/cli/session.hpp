// What every simulating command sets up the same way: scenario, engine (with overrides),
// fingers, compiled model, simulator; and the options that choose them.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/registry.hpp"

namespace ff::cli {

struct SessionOptions {
  std::string scenario;
  std::string engine;                   ///< --engine overrides the scenario's
  std::vector<std::string> engine_set;  ///< --engine-set key=value
  int threads = 0;                      ///< 0: all cores
  long seed = -1;                       ///< -1: the scenario's
};
void add_session_options(CLI::App& sub, SessionOptions& o);

struct Session {
  explicit Session(const SessionOptions& o);
  Scenario scenario;
  std::string engine_name;
  std::map<std::string, std::string> engine_settings;
  PluginPtr<Engine> engine{nullptr, nullptr};
  std::shared_ptr<const GraspModel> model;
  std::unique_ptr<GraspSimulator> simulator;
  int threads = 0;
  std::uint64_t seed = 1;
};

/// "x=1.5,thz=10" (mm, deg) → offset pose in the TCP frame. InputError on a bad term.
Pose parse_offset(const std::string& text);
nlohmann::json record_json(const GraspRecord& r, const Session& s);
void print_record(const GraspRecord& r);

}  // namespace ff::cli
