// The ODE engine's settings (docs/engines.md, "ODE"): what each one does, its default and its
// unit are in settings_table(); a scenario's `engine.settings` and `--engine-set` set them by
// name, and an unknown name is refused listing these.
#pragma once
#include <vector>

#include "fingerforge/sdk/engine_settings.hpp"

namespace ff::ode {

struct Settings {
  double erp, cfm;                  // the joints' error reduction and constraint force mixing
  double contact_erp, contact_cfm;  // the contact joints'
  double coupling_gain;             // 1/s: finger-centring feedback on the motor targets
  double coupling_stiffness;        // N/m: the rack, as a spring between the two joint positions
  double coupling_damping;          // N·s/m
  double surface_layer_m;
  double contact_tracking_m;  // ContactQuery::find_tracked's tolerance (0: found every step)
  int coulomb_solves;         // at most this many solves of a step with contacts (1: no re-solve)
  double patch_angle_rad;     // friction per patch of points whose normals lie within this (0: per point)
  bool guess_friction;        // a step's first solve starts from last step's friction (checked: guess_failed)
  bool guess_pressed;         // and a point pressed last step, its friction guessed, is pressed again (the same check)
  bool guess_passes;          // and Coulomb's further passes start from the pass before (the same check)
  bool check_guesses;         // every solve a guess found is solved again with every row bounded, and compared (tests)
  bool friction_cone;         // Coulomb's passes bound a sticking point's friction by its cone, not its box's corner
  int sleep_steps;            // a body still for this many steps sleeps (0: never; docs/engines.md, ODE)
  double sleep_speed_m_s;     // "still": slower than this
  double sleep_spin_rad_s;    // and turning slower than this
};

/// The settings by name, with their defaults, bounds and the factor from the file's unit.
const std::vector<SettingSpec<Settings>>& settings_table();

}  // namespace ff::ode
