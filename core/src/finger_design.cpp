#include "fingerforge/finger_design.hpp"

#include <cmath>
#include <sstream>

#include "fingerforge/finger_host.hpp"
#include "fingerforge/scenario.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/number_text.hpp"

namespace ff {
void check_finger_sections(const Scenario& s, const Registry& registry) {
  for (const auto& [name, node] : s.fingers.sections) {
    const PluginInfo* plugin = registry.find(PluginKind::Fingers, name);
    if (!plugin) {
      std::string core_keys;
      for (const char* k : kCoreFingersKeys) core_keys += std::string(k) + ", ";
      const std::string known = registry.known_names(PluginKind::Fingers);
      throw InputError(s.file.string() + (node.line > 0 ? ":" + std::to_string(node.line) + ":" + std::to_string(node.column) : "") +
                       ": fingers." + name + ": unknown key; expected one of: " + core_keys + "or the section of a fingers plugin: " + (known.empty() ? "(none found)" : known));
    }
    (void)registry.create<FingerGenerator>(plugin->name)->parameters(s);  // reads and checks its section
  }
}

Scenario load_checked_scenario(const std::filesystem::path& file) {
  Scenario s = load_scenario(file);
  check_finger_sections(s, Registry::global());
  return s;
}

ParamValues resolve_values(const std::vector<ParamSpec>& specs, const ParamValues& given) {
  ParamValues out;
  for (const auto& p : specs) out[p.name] = p.start;
  for (const auto& [name, v] : given) {
    const ParamSpec* spec = nullptr;
    for (const auto& p : specs)
      if (p.name == name) spec = &p;
    if (!spec) throw InputError("parameter '" + name + "' is not one of this method's: " + parameter_names(specs));
    if (!std::isfinite(v)) throw InvalidDesign("parameter " + name + " = " + std::to_string(v) + " is not a number");
    if (spec->fixed && v != spec->start) {
      std::ostringstream o;
      o << "parameter " << name << " is fixed at " << spec->start << ' ' << spec->unit << "; " << v << " was given";
      throw InvalidDesign(o.str());
    }
    if (v < spec->min || v > spec->max) {
      std::ostringstream o;
      o << "parameter " << name << " = " << v << ' ' << spec->unit << " is outside its bounds [" << spec->min << ", "
        << spec->max << "]";
      throw InvalidDesign(o.str());
    }
    out[name] = v;
  }
  return out;
}

ParamValues parse_param_terms(const std::vector<std::string>& terms) {
  ParamValues out;
  for (const std::string& t : terms) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--param '" + t + "': expected name=value, e.g. cutdepth=4.5");
    const std::string value = t.substr(eq + 1);
    const std::optional<double> v = parse_number(value);
    if (!v) throw InputError("--param '" + t + "': '" + value + "' is not a number (units are the parameter's own: mm or deg)");
    out[t.substr(0, eq)] = *v;
  }
  return out;
}

FingerMethod load_finger_method(const Registry& registry, const Scenario& s, const std::string& method) {
  FingerMethod m;
  m.plugin = registry.require(PluginKind::Fingers, method).name;  // "pfo" → "pfo-openscad": aliases are the plugins'

  m.generator = registry.create<FingerGenerator>(m.plugin);
  m.params = m.generator->parameters(s);
  return m;
}

GeneratedFingers generate_fingers(const FingerMethod& method, const Scenario& s, const TriMesh& object,
                                  const ParamValues& values) {
  FingerRequest req;
  req.scenario = &s;
  req.object = &object;
  req.values = resolve_values(method.params, values);
  req.host = &core_finger_host();
  GeneratedFingers g;
  g.pair = method.generator->generate(req);
  g.pair.method = method.plugin;
  g.pair.params = req.values;
  std::ostringstream d;
  d << method.plugin;
  for (const auto& [k, v] : req.values) d << ' ' << k << '=' << v;
  g.pair.description = d.str();
  set_mounts(g.pair, s);
  g.left_check = check_printable(g.pair.left, s.fingers.wall_check_cell_m);
  g.right_check = check_printable(g.pair.right, s.fingers.wall_check_cell_m);
  for (Side side : {Side::Left, Side::Right}) {
    const PrintCheck& c = side == Side::Left ? g.left_check : g.right_check;
    const std::string problems = c.problems(s.fingers.min_wall_m);
    if (!problems.empty())
      throw InvalidDesign(std::string(to_string(side)) + " finger (" + g.pair.description + ") is not printable: " + problems);
  }
  g.clearance = closed_clearance(s, object, g.pair);
  return g;
}

}  // namespace ff
