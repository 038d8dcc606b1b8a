#include "fingerforge/record_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "fingerforge/sdk/error.hpp"

namespace ff {

namespace {

using nlohmann::json;

json num(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}
double num_from(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::nan("");
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  throw std::invalid_argument("'" + s + "' is not a number");
}
json vec(const Vec3& v) { return {num(v.x()), num(v.y()), num(v.z())}; }
Vec3 vec_from(const json& j) { return {num_from(j.at(0)), num_from(j.at(1)), num_from(j.at(2))}; }
json pose(const Pose& X) {
  json a = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a.push_back(num(X.linear()(r, c)));
    a.push_back(num(X.translation()(r)));
  }
  return a;
}
Pose pose_from(const json& j) {
  if (j.size() != 12) throw std::invalid_argument("a pose has 12 numbers");
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = num_from(j.at(4 * r + c));
    X.translation()(r) = num_from(j.at(4 * r + 3));
  }
  return X;
}

}  // namespace

std::string record_to_json_line(const GraspRecord& r) {
  json contacts = json::array();
  for (const Contact& c : r.contacts_at_hold)
    contacts.push_back({c.body_a, c.body_b, vec(c.p_W), vec(c.n_W), num(c.depth_m), vec(c.f_a_W)});
  const json j = {{"outcome", static_cast<int>(r.outcome)},
                  {"reason", r.reason},
                  {"X_OT_grasp", pose(r.X_OT_grasp)},
                  {"X_TO_final", pose(r.X_TO_final)},
                  {"X_WO_final", pose(r.X_WO_final)},
                  {"error_mm", num(r.error_mm)},
                  {"error_deg", num(r.error_deg)},
                  {"slip_m", num(r.slip_m)},
                  {"contacts_at_hold", contacts},
                  {"sim_time_s", num(r.sim_time_s)},
                  {"wall_ms", num(r.wall_ms)},
                  {"steps", r.steps}};
  return j.dump();
}

GraspRecord record_from_json_line(std::string_view line, const std::string& where) {
  try {
    const json j = json::parse(line);
    GraspRecord r;
    const int o = j.at("outcome").get<int>();
    if (o < 0 || o > static_cast<int>(Outcome::Failure)) throw std::invalid_argument("outcome " + std::to_string(o));
    r.outcome = static_cast<Outcome>(o);
    r.reason = j.at("reason").get<std::string>();
    r.X_OT_grasp = pose_from(j.at("X_OT_grasp"));
    r.X_TO_final = pose_from(j.at("X_TO_final"));
    r.X_WO_final = pose_from(j.at("X_WO_final"));
    r.error_mm = num_from(j.at("error_mm"));
    r.error_deg = num_from(j.at("error_deg"));
    r.slip_m = num_from(j.at("slip_m"));
    for (const json& c : j.at("contacts_at_hold")) {
      Contact k;
      k.body_a = c.at(0).get<int>();
      k.body_b = c.at(1).get<int>();
      k.p_W = vec_from(c.at(2));
      k.n_W = vec_from(c.at(3));
      k.depth_m = num_from(c.at(4));
      k.f_a_W = vec_from(c.at(5));
      r.contacts_at_hold.push_back(k);
    }
    r.sim_time_s = num_from(j.at("sim_time_s"));
    r.wall_ms = num_from(j.at("wall_ms"));
    r.steps = j.at("steps").get<long>();
    return r;
  } catch (const std::exception& e) {
    throw InputError(where + ": not a grasp record (" + e.what() + ")");
  }
}

}  // namespace ff
