#include "pfo_render.hpp"


namespace ff::pfo {

PfoSpec section(const Scenario& s, const std::string& method) {
  std::string written_as = "pfo";
  const SectionNode* node = find_section(s, {"pfo", "pfo-openscad"}, &written_as);
  if (!node)
    throw InputError(s.file.string() + ": fingers.pfo: the " + method +
                     " method needs a fingers.pfo section (the finger script and its parameters)");
  SectionFields f(*node, "fingers." + written_as, s.file);
  PfoSpec pfo;
  pfo.script = f.existing_file("script", {".scad"});
  pfo.params = read_parameters(f.map("parameters"));
  pfo.timeout_s = f.number_in("timeout_s", 1, 3600, 120.0);
  f.finish();
  return pfo;
}

TriMesh render_finger(const FingerHost& host, const PfoSpec& pfo, const ParamValues& values, Side side) {
  std::map<std::string, std::string> defines;
  for (const auto& [k, v] : values) defines[k] = scad_number(v);
  defines["finger"] = scad_string(to_string(side));
  TriMesh mesh;
  try {
    mesh = host.render_scad(pfo.script, defines, pfo.timeout_s);
  } catch (const InputError& e) {
    throw InvalidDesign(pfo.script.string() + " (" + to_string(side) + " finger) gave no valid mesh: " + e.what());
  } catch (const RuntimeError& e) {
    throw InvalidDesign(std::string(to_string(side)) + " finger: " + e.what());
  }
  if (mesh.empty()) throw InvalidDesign(pfo.script.string() + ": the " + to_string(side) + " finger is empty");
  return mesh;
}

}  // namespace ff::pfo
