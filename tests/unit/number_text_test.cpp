// Numbers and lists given as text: engine settings, --param, --offset, --engines, --axes.
#include <gtest/gtest.h>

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
