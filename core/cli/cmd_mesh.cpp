// `fingerforge mesh FILE`: reads a mesh and reports what a solid needs.
#include "common.hpp"
#include "fingerforge/mesh_io.hpp"
#include "fingerforge/units.hpp"

namespace ff::cli {

Command add_mesh_command(CLI::App& app) {
  auto* sub = app.add_subcommand("mesh", "Inspect a mesh file (STL binary/ASCII, OBJ): size, volume, closedness");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto solid = std::make_shared<bool>(false);
  sub->add_option("FILE", *file, "Mesh file (.stl or .obj)")->required();
  sub->add_flag("--json", *json, "Print one JSON object on stdout");
  sub->add_flag("--solid", *solid, "Exit 2 unless the mesh is a closed, consistently oriented solid");
  return {sub, [=] {
            const MeshFile mf = read_mesh(*file);
            const TriMesh& m = mf.mesh;
            const Aabb box = bounding_box(m);
            const MeshTopology topo = analyze_topology(m);
            const double vol_mm3 = signed_volume(m) * 1e9;
            const double area_mm2 = surface_area(m) * 1e6;
            const bool outward = vol_mm3 > 0;
            if (*json) {
              nlohmann::json out{{"file", *file},
                                 {"format", to_string(mf.format)},
                                 {"triangles", m.triangle_count()},
                                 {"triangles_in_file", mf.triangles_in_file},
                                 {"degenerate_dropped", mf.degenerate_dropped},
                                 {"vertices", m.vertices.size()},
                                 {"bbox_min_mm", mm3(box.min)},
                                 {"bbox_max_mm", mm3(box.max)},
                                 {"bbox_size_mm", mm3(box.size())},
                                 {"area_mm2", area_mm2},
                                 {"volume_mm3", vol_mm3},
                                 {"closed", topo.closed()},
                                 {"open_edges", topo.open_edges},
                                 {"non_manifold_edges", topo.non_manifold_edges},
                                 {"misoriented_edges", topo.misoriented_edges},
                                 {"consistently_oriented", topo.consistently_oriented()},
                                 {"outward_normals", outward}};
              std::cout << out.dump(2) << '\n';
            } else {
              std::printf("%s: %s, %zu triangles (%zu in file, %zu degenerate dropped), %zu vertices\n", file->c_str(),
                          to_string(mf.format), m.triangle_count(), mf.triangles_in_file, mf.degenerate_dropped,
                          m.vertices.size());
              std::printf("  bbox min %.3f %.3f %.3f mm, max %.3f %.3f %.3f mm, size %.3f x %.3f x %.3f mm\n",
                          box.min.x() * 1e3, box.min.y() * 1e3, box.min.z() * 1e3, box.max.x() * 1e3, box.max.y() * 1e3,
                          box.max.z() * 1e3, box.size().x() * 1e3, box.size().y() * 1e3, box.size().z() * 1e3);
              std::printf("  area %.3f mm2, volume %.3f mm3\n", area_mm2, vol_mm3);
              std::printf("  closed: %s (open edges %zu, non-manifold edges %zu), orientation: %s%s\n",
                          topo.closed() ? "yes" : "no", topo.open_edges, topo.non_manifold_edges,
                          topo.consistently_oriented() ? "consistent" : "inconsistent",
                          topo.closed() ? (outward ? ", outward" : ", inward") : "");
            }
            if (*solid && (!topo.closed() || !topo.consistently_oriented() || !outward)) {
              std::cerr << "fingerforge: error: " << *file << ": not a solid (" << topo.open_edges << " open edges, "
                        << topo.non_manifold_edges << " non-manifold, " << topo.misoriented_edges << " misoriented"
                        << (outward ? "" : ", inward normals") << ")\n";
              return kExitInput;
            }
            return kExitOk;
          }};
}

}  // namespace ff::cli
