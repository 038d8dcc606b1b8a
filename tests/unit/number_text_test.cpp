// Numbers and lists given as text: engine settings, --param, --offset, --engines, --axes.
#include <gtest/gtest.h>

#include "fingerforge/sdk/engine_settings.hpp"
#include "fingerforge/sdk/number_text.hpp"

using namespace ff;

TEST(NumberText, WholeTextMustBeOneFiniteNumber) {
  EXPECT_EQ(parse_number("1e-3"), 1e-3);
  EXPECT_EQ(parse_number("-2.5"), -2.5);
  for (const char* bad : {"", "1mm", "1.0.0", "nan", "inf", "1e999", " "}) EXPECT_FALSE(parse_number(bad)) << bad;
}

TEST(NumberText, SettingOutOfRangeNamesTheKey) {
  EXPECT_EQ(setting_number("erp", "0.5", 0, 1), 0.5);
  try {
    setting_number("erp", "2", 0, 1);
    FAIL() << "accepted 2 for [0, 1]";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("settings.erp: '2'"), std::string::npos) << e.what();
  }
  const std::string msg = unknown_setting("ode", "epr", {{"erp", "0.2"}, {"cfm", "1e-10"}}).what();
  EXPECT_EQ(msg, "settings.epr: unknown ode setting; known: cfm, erp");
}

TEST(NumberText, CommaListDropsEmptyItems) {
  EXPECT_EQ(comma_list("ode,bullet,simbody"), (std::vector<std::string>{"ode", "bullet", "simbody"}));
  EXPECT_EQ(comma_list(",ode,,bullet,"), (std::vector<std::string>{"ode", "bullet"}));
  EXPECT_TRUE(comma_list("").empty());
  EXPECT_EQ(comma_list("x"), (std::vector<std::string>{"x"}));
}

// The settings table of sdk/engine_settings.hpp: one row per setting.
namespace {
struct ToySettings {
  double layer_m;
  int iterations;
  bool split;
  std::string integrator;
  double coupling_gain, coupling_stiffness, coupling_damping, contact_tracking_m;
};
std::vector<ff::SettingSpec<ToySettings>> toy_table() {
  std::vector<ff::SettingSpec<ToySettings>> t{{"layer_mm", "0.05", 0, 10, 1e-3, &ToySettings::layer_m},
                                              {"iterations", "500", 1, 1000, 1, &ToySettings::iterations},
                                              {"split", "1", 0, 1, 1, &ToySettings::split},
                                              {"integrator", "rk3", 0, 0, 1, &ToySettings::integrator, {"rk3", "cpodes"}}};
  ff::add_shared_settings(t);
  return t;
}
}  // namespace

TEST(EngineSettings, DefaultsComeFromTheTextAndGivenValuesOverThemInTheKeysUnit) {
  const auto table = toy_table();
  const ToySettings d = ff::parse_settings(table, {}, "toy");
  EXPECT_EQ(d.layer_m, 0.05 * 1e-3);  // the default text, parsed and scaled: what writing it out gives
  EXPECT_EQ(d.iterations, 500);
  EXPECT_TRUE(d.split);
  EXPECT_EQ(d.integrator, "rk3");
  EXPECT_EQ(d.coupling_gain, 50);
  EXPECT_EQ(d.contact_tracking_m, 1e-6);
  const ToySettings g = ff::parse_settings(table, {{"layer_mm", "2"}, {"iterations", "12.9"}, {"split", "0"}, {"integrator", "cpodes"}}, "toy");
  EXPECT_EQ(g.layer_m, 2e-3);
  EXPECT_EQ(g.iterations, 12);
  EXPECT_FALSE(g.split);
  EXPECT_EQ(g.integrator, "cpodes");
  const auto defaults = ff::setting_defaults(table);
  EXPECT_EQ(defaults.at("layer_mm"), "0.05");
  EXPECT_EQ(defaults.size(), 8u);
  EXPECT_EQ(ff::parse_settings(table, defaults, "toy").layer_m, d.layer_m);
}

TEST(EngineSettings, BadValuesAreRefusedNamingTheKeyAndWhatIsAllowed) {
  const auto table = toy_table();
  auto message = [&](const std::map<std::string, std::string>& given) {
    try {
      ff::parse_settings(table, given, "toy");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message({{"layer_mm", "11"}}).find("settings.layer_mm: '11' is not a number in [0"), std::string::npos)
      << message({{"layer_mm", "11"}});
  EXPECT_NE(message({{"iterations", "0"}}).find("settings.iterations"), std::string::npos);
  EXPECT_EQ(message({{"integrator", "euler"}}), "settings.integrator: 'euler' is not a toy integrator; known: rk3, cpodes");
  EXPECT_NE(message({{"layr_mm", "1"}}).find("settings.layr_mm: unknown toy setting; known: contact_tracking_mm, coupling_damping_n_s_m"),
            std::string::npos)
      << message({{"layr_mm", "1"}});
}
