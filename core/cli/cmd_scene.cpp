// `fingerforge scene SCENARIO -o DIR [--method …] [--png FILE]`: the scenario at its nominal
// grasp as a picture. Writes the object, fixture, gripper base and both fingers (open) as STL
// in the world frame (mm) and a scene.scad that imports them in colour; with --png renders it
// through openscad (under xvfb-run when there is no display). docs/render-pictures.sh redraws
// every scenario's picture with this.
#include <cstdlib>
#include <filesystem>

#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/process.hpp"
#include "session.hpp"

namespace ff::cli {

Command add_scene_command(CLI::App& app) {
  auto* sub = app.add_subcommand("scene", "Write the scenario at its nominal grasp as STL + scene.scad, optionally a PNG");
  auto opt = std::make_shared<SessionOptions>();
  opt->base_by_default = true;
  auto out = std::make_shared<std::string>();
  auto png = std::make_shared<std::string>();
  sub->add_option("SCENARIO", opt->scenario, "Scenario YAML file")->required();
  add_finger_options(*sub, *opt);
  sub->add_option("-o,--output", *out, "Folder for the scene files")->required();
  sub->add_option("--png", *png, "Render the scene to this PNG (openscad; xvfb-run without a display)");
  return {sub, [=] {
            const Scenario s = load_checked_scenario(opt->scenario);
            const TriMesh object = load_solid(s.object.mesh, "object");
            const FingerChoice choice = choose_fingers(*opt, s, object);
            const GraspModel m = compile_model(s, choice.fingers.pair, &object);
            const std::filesystem::path dir = *out;
            std::filesystem::create_directories(dir);
            const Pose X_WT = s.object.X_WO * s.X_OT_nominal;
            struct Part {
              const char* name;
              TriMesh mesh;
              Pose X_W;
              const char* colour;
            };
            std::vector<Part> parts{{"object", object, s.object.X_WO, "\"SteelBlue\""},
                                    {"left", m.fingers.left, X_WT * m.X_TFl_open, "\"Orange\""},
                                    {"right", m.fingers.right, X_WT * m.X_TFr_open, "\"Orange\""}};
            parts.push_back({"gripper", m.base_mesh, X_WT * m.X_TG, "\"DimGray\""});
            if (s.fixture.mesh) parts.push_back({"fixture", load_solid(*s.fixture.mesh, "fixture"), s.fixture.X_WF, "\"Tan\""});
            std::string scad = "// " + s.name + " at its nominal grasp, gripper open; made by fingerforge scene\n";
            for (Part& p : parts) {
              transform(p.mesh, p.X_W);
              write_stl(dir / (std::string(p.name) + ".stl"), p.mesh);
              scad += std::string("color(") + p.colour + (std::string(p.name) == "gripper" ? ", 0.6" : "") + ") import(\"" +
                      p.name + ".stl\");\n";
            }
            write_file_atomic(dir / "scene.scad", scad);
            if (!png->empty()) {
              std::vector<std::string> argv{"openscad", "-o", std::filesystem::absolute(*png).string(), "--imgsize=900,700",
                                            "--viewall", "--autocenter", "--camera=0,0,0,60,0,35,0",
                                            "--colorscheme=Tomorrow", (dir / "scene.scad").string()};
              if (!std::getenv("DISPLAY")) argv.insert(argv.begin(), {"xvfb-run", "-a", "-s", "-screen 0 1024x768x24"});
              const ProcessResult r = run_process(argv, 120);
              if (r.exit_code != 0 || !std::filesystem::exists(*png))
                throw RuntimeError(*png + ": openscad could not render the scene (exit " + std::to_string(r.exit_code) + "): " + r.err);
            }
            std::printf("scene of %s written to %s%s\n", s.name.c_str(), dir.c_str(), png->empty() ? "" : (", picture " + *png).c_str());
            return kExitOk;
          }};
}

}  // namespace ff::cli
