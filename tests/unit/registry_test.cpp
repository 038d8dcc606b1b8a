// The plugin registry: the handshake refuses mismatched or foreign shared objects by name and
// keeps loading the others.
#include <gtest/gtest.h>

#include <fstream>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/error.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/sdk/optimizer.hpp"
#include "fingerforge/registry.hpp"

using namespace ff;

namespace {
std::filesystem::path plugin(const std::string& name) { return std::filesystem::path(FF_TEST_PLUGIN_DIR) / (name + ".so"); }
const PluginRefusal* refusal_for(const Registry& r, const std::filesystem::path& p) {
  for (const auto& x : r.refusals())
    if (x.path == p) return &x;
  return nullptr;
}
}  // namespace

TEST(Registry, GoodPluginLoads) {
  Registry r;
  ASSERT_TRUE(r.load(plugin("test-plugin-good")));
  const PluginInfo* p = r.find(PluginKind::Optimizer, "test-good");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->version, "1.0");
  EXPECT_TRUE(p->has("test"));
}

TEST(Registry, VersionMismatchRefusedNamingBothVersions) {
  Registry r;
  EXPECT_FALSE(r.load(plugin("test-plugin-bad-version")));
  const PluginRefusal* x = refusal_for(r, plugin("test-plugin-bad-version"));
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("999"), std::string::npos) << x->reason;
  EXPECT_NE(x->reason.find("version " + std::to_string(FINGERFORGE_PLUGIN_API_VERSION)), std::string::npos) << x->reason;
}

// A plugin with this fingerforge's descriptor but built against another version of its kind's
// interface would call through a stale vtable: refused, naming the interface and both versions.
TEST(Registry, InterfaceVersionMismatchRefusedNamingTheInterfaceAndBothVersions) {
  Registry r;
  EXPECT_FALSE(r.load(plugin("test-plugin-bad-interface")));
  const PluginRefusal* x = refusal_for(r, plugin("test-plugin-bad-interface"));
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("version " + std::to_string(FF_SDK_ENGINE_VERSION + 1) + " of the engine interface"), std::string::npos)
      << x->reason;
  EXPECT_NE(x->reason.find("this fingerforge has version " + std::to_string(FF_SDK_ENGINE_VERSION)), std::string::npos)
      << x->reason;
  EXPECT_EQ(r.find(PluginKind::Engine, "stale-engine"), nullptr);
  // each kind is checked against its own interface's version
  EXPECT_EQ(interface_version(PluginKind::Engine), FF_SDK_ENGINE_VERSION);
  EXPECT_EQ(interface_version(PluginKind::Fingers), FF_SDK_FINGERS_VERSION);
  EXPECT_EQ(interface_version(PluginKind::Optimizer), FF_SDK_OPTIMIZER_VERSION);
}

TEST(Registry, DescriptorSizeMismatchRefused) {
  Registry r;
  EXPECT_FALSE(r.load(plugin("test-plugin-bad-size")));
  EXPECT_NE(refusal_for(r, plugin("test-plugin-bad-size"))->reason.find("descriptor size"), std::string::npos);
}

TEST(Registry, MissingEntryPointRefused) {
  Registry r;
  EXPECT_FALSE(r.load(plugin("test-plugin-no-entry")));
  EXPECT_NE(refusal_for(r, plugin("test-plugin-no-entry"))->reason.find("no entry point"), std::string::npos);
}

TEST(Registry, NotASharedObjectRefused) {
  const auto bogus = std::filesystem::temp_directory_path() / "fingerforge-bogus-plugin.so";
  { std::ofstream(bogus) << "not an ELF file"; }
  Registry r;
  EXPECT_FALSE(r.load(bogus));
  EXPECT_NE(refusal_for(r, bogus)->reason.find("dlopen failed"), std::string::npos);
  std::filesystem::remove(bogus);
}

TEST(Registry, ScanLoadsGoodOnesAndRefusesTheRest) {
  Registry r;
  r.scan({FF_TEST_PLUGIN_DIR});
  EXPECT_EQ(r.plugins().size(), 1u);  // good; its copy "duplicate" is refused
  EXPECT_EQ(r.refusals().size(), 5u);  // bad version, bad size, bad interface, no entry, duplicate
  const PluginRefusal* dup = refusal_for(r, plugin("test-plugin-good"));
  const PluginRefusal* dup2 = refusal_for(r, plugin("test-plugin-duplicate"));
  const PluginRefusal* d = dup ? dup : dup2;
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->reason.find("duplicate"), std::string::npos);
  EXPECT_NE(d->reason.find("test-plugin-duplicate"), std::string::npos) << d->reason;
  EXPECT_NE(d->reason.find("test-plugin-good"), std::string::npos) << d->reason;
}

TEST(Registry, UnknownNameListsKnownOnes) {
  Registry r;
  r.load(plugin("test-plugin-good"));
  try {
    r.require(PluginKind::Optimizer, "nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test-good"), std::string::npos);
  }
}

// Asking by name for a plugin that was found but refused says so, with its path and the reason,
// instead of "unknown engine 'stale-engine'" (which sends the user looking for a missing file).
TEST(Registry, RequestForARefusedPluginNamesItsPathAndWhy) {
  Registry r;
  r.load(plugin("test-plugin-good"));
  r.load(plugin("test-plugin-bad-interface"));
  try {
    r.require(PluginKind::Engine, "stale-engine");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("engine 'stale-engine' was found at " + plugin("test-plugin-bad-interface").string()),
              std::string::npos) << what;
    EXPECT_NE(what.find("of the engine interface"), std::string::npos) << what;
  }
  // the same name asked as another kind is unknown there, listing that kind's plugins
  try {
    r.require(PluginKind::Optimizer, "stale-engine");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown optimizer 'stale-engine'; known: test-good"), std::string::npos) << e.what();
  }
}

// A plugin of another API version has a descriptor whose fields cannot be trusted, so its name
// is not read; an unknown name then still points at that file.
TEST(Registry, UnknownNameMentionsPluginsRefusedUnread) {
  Registry r;
  r.load(plugin("test-plugin-bad-version"));
  try {
    r.require(PluginKind::Engine, "future");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown engine 'future'"), std::string::npos) << what;
    EXPECT_NE(what.find("refused without a readable name: " + plugin("test-plugin-bad-version").string()),
              std::string::npos) << what;
  }
}

TEST(Registry, BuildTreeEnginesAreFound) {
  const Registry& r = Registry::global();
  EXPECT_NE(r.find(PluginKind::Engine, "ode"), nullptr);
}

// A plugin is created only as the interface of its own kind: asking for an engine by the name of
// a fingers plugin finds no engine (and lists the engines) instead of casting one kind to another.
TEST(Registry, CreateFindsThePluginOfTheInterfacesKindOnly) {
  const Registry& r = Registry::global();
  ASSERT_NE(r.find(PluginKind::Fingers, "ifm-imprint"), nullptr);
  try {
    r.create<Engine>("ifm-imprint");
    FAIL() << "a fingers plugin was created as an engine";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ode"), std::string::npos) << e.what();
  }
  EXPECT_NE(r.create<FingerGenerator>("ifm-imprint").get(), nullptr);
  EXPECT_NE(r.create<Engine>("ode").get(), nullptr);
}

// Method names are the plugins' own: `pfo` and `ifm` are aliases the two generators declare,
// not names core knows. An alias finds its plugin, is listed with it, and cannot be taken twice.
TEST(Registry, AliasesDeclaredByPluginsFindThem) {
  Registry r;
  const std::filesystem::path dir = std::filesystem::path(FF_BINARY_DIR) / "plugins";
  ASSERT_TRUE(r.load(dir / "ff-fingers-ifm-imprint.so"));
  const PluginInfo* by_alias = r.find(PluginKind::Fingers, "ifm");
  ASSERT_NE(by_alias, nullptr);
  EXPECT_EQ(by_alias->name, "ifm-imprint");
  EXPECT_EQ(by_alias->aliases, std::vector<std::string>{"ifm"});
  EXPECT_EQ(r.find(PluginKind::Engine, "ifm"), nullptr);  // per kind
  EXPECT_EQ(r.find(PluginKind::Fingers, "pfo"), nullptr);  // not loaded here: no name of core's own
  try {
    r.require(PluginKind::Fingers, "nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ifm-imprint (also ifm)"), std::string::npos) << e.what();
  }
  EXPECT_NE(r.create<FingerGenerator>("ifm").get(), nullptr);
  // a second copy claims the same name and alias: refused
  EXPECT_FALSE(r.load(dir / "ff-fingers-ifm-imprint.so"));
}
