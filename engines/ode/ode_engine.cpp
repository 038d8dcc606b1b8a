// The ODE engine plugin: Open Dynamics Engine 0.16 stepping core's contacts as contact joints.
// Contacts come from core (sdk/contact.hpp): before each step the world asks its ContactQuery
// for the manifold of every touching pair and makes each point a contact joint with Coulomb
// friction bounds; where friction itself raises the normal forces the step is solved again
// until Coulomb's law holds (coulomb.cpp). The world and its parts: world.hpp.
#include <map>
#include <memory>
#include <string>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/engine_settings.hpp"
#include "fingerforge/sdk/plugin.hpp"
#include "settings.hpp"
#include "world.hpp"

namespace {

using namespace ff;
using ff::ode::OdeModel;
using ff::ode::settings_table;

class OdeEngine final : public Engine {
 public:
  std::map<std::string, std::string> default_settings() const override { return setting_defaults(settings_table()); }
  std::string contact_handling() const override { return "core field contacts as ODE contact joints (dWorldStep)"; }
  std::shared_ptr<const Model> compile(const ModelDesc& d) const override { return std::make_shared<OdeModel>(d, settings_table(), "ode"); }
};

const char* const kCaps[] = {"core-contacts", "stiction", "kinematic-base", "coupled-fingers", "contact-forces", nullptr};

}  // namespace

FINGERFORGE_PLUGIN(FF_PLUGIN_ENGINE, "ode", "0.1.0", "Open Dynamics Engine 0.16 (dWorldStep, core contacts as contact joints)",
                   OdeEngine, kCaps)
