#include "settings.hpp"

namespace ff::ode {

const std::vector<SettingSpec<Settings>>& settings_table() {
  static const std::vector<SettingSpec<Settings>> table = [] {
    std::vector<SettingSpec<Settings>> t{{"erp", "0.2", 0, 1, 1, &Settings::erp},
                                         {"cfm", "1e-10", 0, 1, 1, &Settings::cfm},
                                         {"contact_erp", "0.2", 0, 1, 1, &Settings::contact_erp},
                                         {"contact_cfm", "3e-8", 0, 1, 1, &Settings::contact_cfm},
                                         {"surface_layer_mm", "0.05", 0, 10, 1e-3, &Settings::surface_layer_m},
                                         {"coulomb_solves", "4", 1, 16, 1, &Settings::coulomb_solves},
                                         {"friction_patch_deg", "0", 0, 45, 3.14159265358979323846 / 180, &Settings::patch_angle_rad},
                                         {"guess_friction", "1", 0, 1, 1, &Settings::guess_friction},
                                         {"friction_cone", "0", 0, 1, 1, &Settings::friction_cone},
                                         {"guess_pressed", "1", 0, 1, 1, &Settings::guess_pressed},
                                         {"guess_passes", "1", 0, 1, 1, &Settings::guess_passes},
                                         {"check_guesses", "0", 0, 1, 1, &Settings::check_guesses},
                                         {"sleep_steps", "20", 0, 100000, 1, &Settings::sleep_steps},
                                         {"sleep_speed_mm_s", "0.02", 0, 1000, 1e-3, &Settings::sleep_speed_m_s},
                                         {"sleep_spin_deg_s", "0.1", 0, 1000, 3.14159265358979323846 / 180, &Settings::sleep_spin_rad_s}};
    add_shared_settings(t);
    return t;
  }();
  return table;
}

}  // namespace ff::ode
