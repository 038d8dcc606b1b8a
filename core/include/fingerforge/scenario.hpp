// Reading a scenario: the YAML file (lengths mm, angles deg, masses g, forces N; see
// docs/scenario.md) parsed, validated and converted to SI once. The Scenario value type itself
// is the plugin SDK's (sdk/scenario.hpp), because finger generators receive it.
#pragma once
#include <filesystem>
#include <string>

#include "fingerforge/alignment_criterion.hpp"
#include "fingerforge/sdk/scenario.hpp"

namespace ff {

/// The engine of a scenario that names none (`engine.name`), and of `init`'s scenarios: the one
/// place core names an engine.
inline constexpr const char* kDefaultEngine = "ode";

/// The engine a scenario runs on: its `engine.name`, or kDefaultEngine when it names none (the
/// SDK's EngineSpec::name stays empty then, as plugins see it).
inline std::string engine_name_of(const Scenario& s) { return s.engine.name.empty() ? kDefaultEngine : s.engine.name; }

/// The keys under `fingers` that core reads; every other key there is a fingers plugin's section.
inline constexpr const char* kCoreFingersKeys[] = {"base", "tcp_depth_mm", "method", "min_wall_mm", "wall_check_cell_mm"};

/// Parses and validates a scenario file. Throws InputError("file:line:col: field: what was
/// expected") for unknown keys, missing required keys, wrong types and out-of-range values.
Scenario load_scenario(const std::filesystem::path& file);
Scenario parse_scenario(const std::string& yaml_text, const std::filesystem::path& file);

/// YAML text as a plugin section (sdk/section.hpp), positions counted in that text.
SectionNode parse_section(const std::string& yaml_text, const std::filesystem::path& file);

}  // namespace ff
