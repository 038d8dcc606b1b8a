// `fingerforge validate SCENARIO`: parses and checks a scenario, loads its solids and prints
// the figures a user checks against their task (sizes in mm, mass in g, stroke, force, grasps).
#include "common.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/finger_design.hpp"
#include "fingerforge/fingers.hpp"
#include "fingerforge/grasp.hpp"
#include "fingerforge/meshes.hpp"
#include "fingerforge/registry.hpp"
#include "fingerforge/scenario.hpp"
#include "fingerforge/units.hpp"

#include <chrono>

namespace ff::cli {

using namespace units;

Command add_validate_command(CLI::App& app) {
  auto* sub = app.add_subcommand("validate", "Check a scenario file and print its summary");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("SCENARIO", *file, "Scenario YAML file")->required();
  sub->add_flag("--json", *json, "Print one JSON object on stdout");
  return {sub, [=] {
            const Scenario s = load_checked_scenario(*file);
            const TriMesh object = load_solid(s.object.mesh, "object");
            const Aabb box = bounding_box(object);
            const double volume_m3 = signed_volume(object);
            std::optional<Aabb> fixture_box;
            if (s.fixture.mesh) fixture_box = bounding_box(load_solid(*s.fixture.mesh, "fixture"));
            const Registry& reg = Registry::global();
            if (!reg.names(PluginKind::Engine).empty()) reg.require(PluginKind::Engine, engine_name_of(s));
            if (!reg.names(PluginKind::Fingers).empty()) {
              try {
                reg.require(PluginKind::Fingers, s.fingers.method);
              } catch (const InputError& e) {
                throw InputError(s.file.string() + ": fingers.method: " + e.what());
              }
            }

            // The contact geometry every grasp uses (docs/engines.md): each solid's distance field
            // and surface samples, built here once as a grasp would (the base fingers stand for
            // generated ones), with what it holds in memory.
            const auto t0 = std::chrono::steady_clock::now();
            const GraspModel model = compile_model(s, base_fingers(s), &object);
            const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const FieldSettings& fs = s.contact.field;
            nlohmann::json solids = nlohmann::json::array();
            std::size_t total_bytes = 0;
            const std::pair<const char*, const SolidField*> fields[] = {{"object", model.object_field.get()},
                                                                        {"fixture", model.fixture_field.get()},
                                                                        {"left finger (base)", model.left_field.get()},
                                                                        {"right finger (base)", model.right_field.get()},
                                                                        {"gripper body", model.base_field.get()}};
            for (const auto& [name, f] : fields) {
              if (!f) continue;
              total_bytes += f->memory_bytes();
              solids.push_back({{"solid", name},
                                {"samples", f->samples().size()},
                                {"active_voxels", f->active_voxels()},
                                {"memory_mib", static_cast<double>(f->memory_bytes()) / (1024.0 * 1024.0)}});
            }
            const nlohmann::json contact{{"voxel_mm", fs.voxel_m * kMToMm},
                                         {"sample_spacing_mm", fs.sample_spacing_m * kMToMm},
                                         {"interior_band_mm", fs.interior_band_m * kMToMm},
                                         {"points_per_pair", s.contact.points_per_pair},
                                         {"solids", solids},
                                         {"memory_mib", static_cast<double>(total_bytes) / (1024.0 * 1024.0)},
                                         {"build_s", build_s}};

            nlohmann::json sweeps = nlohmann::json::object();
            for (const auto& ax : s.sweeps) {
              const double f = ax.angular() ? kRadToDeg : kMToMm;
              sweeps[ax.axis] = {{"min", ax.min * f}, {"step", ax.step * f}, {"max", ax.max * f}, {"grasps", ax.samples()},
                                 {"unit", ax.angular() ? "deg" : "mm"}};
            }
            auto shape = [](const FingerShape& f) {
              return nlohmann::json{{"shape", to_string(f.kind)},
                                    {"size_mm", {f.thickness_m * kMToMm, f.width_m * kMToMm, f.length_m * kMToMm}}};
            };
            nlohmann::json out{
                {"scenario", s.name},
                {"file", *file},
                {"object",
                 {{"mesh", s.object.mesh.string()},
                  {"triangles", object.triangle_count()},
                  {"bbox_min_mm", mm3(box.min)},
                  {"bbox_max_mm", mm3(box.max)},
                  {"bbox_size_mm", mm3(box.size())},
                  {"volume_mm3", volume_m3 * 1e9},
                  {"mass_g", s.object.mass_kg * kKgToG},
                  {"pose", pose_json(s.object.X_WO)}}},
                {"fixture", fixture_box ? nlohmann::json{{"mesh", s.fixture.mesh->string()},
                                                         {"bbox_size_mm", mm3(fixture_box->size())},
                                                         {"pose", pose_json(s.fixture.X_WF)}}
                                        : nlohmann::json("ground plane")},
                {"material", {{"friction_finger_object", s.material.mu_finger_object},
                              {"friction_object_fixture", s.material.mu_object_fixture}}},
                {"gripper", {{"urdf", s.gripper.urdf.string()},
                             {"stroke_mm", s.gripper.stroke_m * kMToMm},
                             {"force_n", s.gripper.force_N},
                             {"finger_mass_g", s.gripper.finger_mass_kg * kKgToG}}},
                {"fingers", {{"left", shape(s.fingers.left)}, {"right", shape(s.fingers.right)},
                             {"method", s.fingers.method}, {"tcp_depth_mm", s.fingers.tcp_depth_m * kMToMm}}},
                {"nominal_grasp", pose_json(s.X_OT_nominal)},
                {"engine", {{"name", engine_name_of(s)}, {"settings", s.engine.settings}}},
                {"experiments",
                 {{"sweeps", sweeps},
                  {"sweep_grasps", s.sweep_grasp_count()},
                  {"evaluation_grasps", s.quality.evaluation.grasps},
                  {"robustness_grasps", s.quality.robustness.grasps}}},
                {"contact_geometry", contact},
                {"quality_weights", s.quality.weights},
                {"seed", s.seed}};
            {
              // the method's parameters, as its plugin declares them with the scenario's overrides
              nlohmann::json params = nlohmann::json::array();
              if (!reg.names(PluginKind::Fingers).empty())
                for (const auto& p : load_finger_method(reg, s, s.fingers.method).params)
                  params.push_back({{"name", p.name}, {"unit", p.unit}, {"start", p.start}, {"min", p.min},
                                    {"max", p.max}, {"fixed", p.fixed}});
              out["fingers"]["parameters"] = params;
              out["fingers"]["sections"] = nlohmann::json::array();
              for (const auto& [name, node] : s.fingers.sections) out["fingers"]["sections"].push_back(name);
            }
            if (*json) {
              std::cout << out.dump(2) << '\n';
              return kExitOk;
            }
            const Vec3 sz = box.size() * kMToMm;
            std::printf("scenario %s (%s): valid\n", s.name.c_str(), file->c_str());
            std::printf("  object: %s, %zu triangles, bbox %.2f x %.2f x %.2f mm, volume %.1f mm3, mass %.1f g\n",
                        s.object.mesh.filename().c_str(), object.triangle_count(), sz.x(), sz.y(), sz.z(), volume_m3 * 1e9,
                        s.object.mass_kg * kKgToG);
            if (fixture_box) {
              const Vec3 fz = fixture_box->size() * kMToMm;
              std::printf("  fixture: %s, bbox %.2f x %.2f x %.2f mm\n", s.fixture.mesh->filename().c_str(), fz.x(), fz.y(), fz.z());
            }
            std::printf("  friction finger-object %.2f, object-fixture %.2f\n", s.material.mu_finger_object,
                        s.material.mu_object_fixture);
            std::printf("  gripper: stroke %.1f mm, force %.1f N, finger mass %.1f g\n", s.gripper.stroke_m * kMToMm,
                        s.gripper.force_N, s.gripper.finger_mass_kg * kKgToG);
            std::printf("  fingers: left %s, right %s, method %s\n", out["fingers"]["left"].dump().c_str(),
                        out["fingers"]["right"].dump().c_str(), s.fingers.method.c_str());
            std::printf("  nominal grasp (TCP in object): %s\n", out["nominal_grasp"].dump().c_str());
            std::printf("  contact geometry: voxel %.3g mm, samples %.3g mm apart, interior band %.3g mm, %d points per pair;"
                        " %.1f MiB in %.2f s\n",
                        fs.voxel_m * kMToMm, fs.sample_spacing_m * kMToMm, fs.interior_band_m * kMToMm, s.contact.points_per_pair,
                        static_cast<double>(total_bytes) / (1024.0 * 1024.0), build_s);
            for (const auto& j : solids)
              std::printf("    %-20s %7zu samples %9zu voxels %7.2f MiB\n", j["solid"].get<std::string>().c_str(),
                          j["samples"].get<std::size_t>(), j["active_voxels"].get<std::size_t>(), j["memory_mib"].get<double>());
            std::printf("  engine: %s\n", engine_name_of(s).c_str());
            std::printf("  experiments: %d sweep grasps (", s.sweep_grasp_count());
            bool first = true;
            for (const auto& ax : s.sweeps) {
              std::printf("%s%s %d", first ? "" : ", ", ax.axis.c_str(), ax.samples());
              first = false;
            }
            std::printf("), evaluation %d grasps, robustness %d grasps\n", s.quality.evaluation.grasps,
                        s.quality.robustness.grasps);
            return kExitOk;
          }};
}

}  // namespace ff::cli
