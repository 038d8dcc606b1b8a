// The plugin SDK's versions against its headers. What crosses the plugin boundary is C++, so a
// change to an interface's headers (a virtual added, a field moved, a type changed) must come
// with a new interface version, or a plugin built before it would load and misread. This test
// holds each interface's headers to the digest recorded beside its version in
// tests/sdk/interfaces.txt and fails, saying what to do, when they differ.
//
// Digest: FNV-1a 64 over the interface's headers (its root header and every SDK header it
// includes, transitively; sdk/plugin.hpp belongs to the descriptor's own entry), each as its
// path and its text with comments and whitespace runs dropped, so rewording a comment needs no
// new version. Every header of the SDK folder is in some interface or listed as a utility
// (compiled into the plugin, never crossing the boundary).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/sdk/fingers.hpp"
#include "fingerforge/sdk/optimizer.hpp"
#include "fingerforge/sdk/plugin.hpp"

namespace {

const std::filesystem::path kSdk = std::filesystem::path(FF_SOURCE_DIR) / "core/include/fingerforge/sdk";
const std::filesystem::path kRecord = std::filesystem::path(FF_SOURCE_DIR) / "tests/sdk/interfaces.txt";

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The text without // and /* */ comments (string and character literals kept), every run of
// whitespace one space.
std::string normalized(const std::string& text) {
  std::string out;
  bool space = false;
  auto put = [&](char c) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      space = true;
      return;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += c;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      put('\n');
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      i = text.find("*/", i + 2);
      if (i == std::string::npos) break;
      ++i;
      put(' ');
    } else if (c == '"' || c == '\'') {
      put(c);
      for (++i; i < text.size() && text[i] != c; ++i) {
        out += text[i];
        if (text[i] == '\\' && i + 1 < text.size()) out += text[++i];
      }
      if (i < text.size()) out += c;
    } else {
      put(c);
    }
  }
  return out;
}

// The SDK headers `root` includes, transitively (names relative to the SDK folder), itself first.
std::set<std::string> closure(const std::string& root, bool with_plugin_header) {
  std::set<std::string> seen;
  std::vector<std::string> todo{root};
  const std::string marker = "#include \"fingerforge/sdk/";
  while (!todo.empty()) {
    const std::string h = todo.back();
    todo.pop_back();
    if (!seen.insert(h).second) continue;
    std::istringstream lines(read_text(kSdk / h));
    for (std::string line; std::getline(lines, line);) {
      const std::size_t at = line.find(marker);
      if (at != 0) continue;
      const std::size_t end = line.find('"', at + marker.size());
      const std::string inc = line.substr(at + marker.size(), end - at - marker.size());
      if (inc == "plugin.hpp" && !with_plugin_header) continue;
      todo.push_back(inc);
    }
  }
  return seen;
}

std::string digest(const std::set<std::string>& headers) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
  };
  for (const std::string& f : headers) {
    mix(f + "\n");
    mix(normalized(read_text(kSdk / f)) + "\n");
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct Interface {
  std::string name, root;
  std::uint32_t version;
  const char* macro;
};
const std::vector<Interface> kInterfaces = {
    {"plugin", "plugin.hpp", FINGERFORGE_PLUGIN_API_VERSION, "FINGERFORGE_PLUGIN_API_VERSION"},
    {"engine", "engine.hpp", FF_SDK_ENGINE_VERSION, "FF_SDK_ENGINE_VERSION"},
    {"fingers", "fingers.hpp", FF_SDK_FINGERS_VERSION, "FF_SDK_FINGERS_VERSION"},
    {"optimizer", "optimizer.hpp", FF_SDK_OPTIMIZER_VERSION, "FF_SDK_OPTIMIZER_VERSION"},
};

struct Record {
  std::map<std::string, std::vector<std::pair<std::uint32_t, std::string>>> history;  // by interface, in file order
  std::set<std::string> utilities;
};

Record read_record() {
  Record r;
  std::istringstream lines(read_text(kRecord));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream w(line);
    std::string kind;
    w >> kind;
    if (kind == "utility") {
      std::string h;
      w >> h;
      r.utilities.insert(h);
    } else {
      std::uint32_t v = 0;
      std::string d;
      w >> v >> d;
      r.history[kind].emplace_back(v, d);
    }
  }
  return r;
}

TEST(SdkDigest, EachInterfacesHeadersMatchTheDigestRecordedForItsVersion) {
  const Record record = read_record();
  for (const Interface& i : kInterfaces) {
    const std::string d = digest(closure(i.root, i.name == "plugin"));
    const auto it = record.history.find(i.name);
    ASSERT_TRUE(it != record.history.end() && !it->second.empty())
        << kRecord.string() << " has no line for the " << i.name << " interface; add: " << i.name << ' ' << i.version << ' ' << d;
    const auto& [last_version, last_digest] = it->second.back();
    if (last_version == i.version)
      EXPECT_EQ(d, last_digest) << "the headers of the " << i.name << " interface (" << i.root
                                << " and what it includes) changed (digest " << d << ", recorded " << last_digest
                                << "), but " << i.macro << " is still " << i.version
                                << ": raise it to " << i.version + 1 << " and append the line '" << i.name << ' '
                                << i.version + 1 << " <the digest this test then prints>' to " << kRecord.string();
    else
      ADD_FAILURE() << i.macro << " is " << i.version << ", but " << kRecord.string() << " records version "
                    << last_version << " last; append the line '" << i.name << ' ' << i.version << ' ' << d << "'";
    // the record is a history: versions only ever go up, each with one digest
    for (std::size_t k = 1; k < it->second.size(); ++k)
      EXPECT_GT(it->second[k].first, it->second[k - 1].first) << i.name << ": versions in " << kRecord.string() << " must rise";
  }
}

TEST(SdkDigest, EveryHeaderOfTheSdkIsInAnInterfaceOrAUtility) {
  const Record record = read_record();
  std::set<std::string> covered = record.utilities;
  for (const Interface& i : kInterfaces)
    for (const std::string& h : closure(i.root, true)) covered.insert(h);
  std::size_t headers = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSdk)) {
    ++headers;
    const std::string h = e.path().filename().string();
    EXPECT_TRUE(covered.count(h)) << "sdk/" << h << " is in no interface and not listed as a utility in " << kRecord.string()
                                  << "; include it from the interface whose types it carries, or add 'utility " << h
                                  << "' if it only ever compiles into a plugin";
  }
  EXPECT_GT(headers, 10u);
  // and a utility must not be part of an interface (its changes would then need a version)
  for (const Interface& i : kInterfaces)
    for (const std::string& h : closure(i.root, true))
      EXPECT_FALSE(record.utilities.count(h)) << h << " is listed as a utility but the " << i.name << " interface includes it";
}

// The plugins of this tree are built the way a stranger's is: against the SDK alone. Linking
// catches a call into core (--no-undefined); this catches an include of a core header, which
// could compile inline code of core's into a plugin unnoticed.
TEST(SdkDigest, InTreePluginsIncludeOnlyTheSdk) {
  const std::filesystem::path root(FF_SOURCE_DIR);
  std::size_t files = 0;
  for (const char* folder : {"engines", "plugins", "tests/plugins", "tests/sdk"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(root / folder)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".cpp" && ext != ".hpp") continue;
      ++files;
      std::istringstream lines(read_text(e.path()));
      int n = 0;
      for (std::string line; std::getline(lines, line);) {
        ++n;
        const std::size_t at = line.find("#include \"fingerforge/");
        if (at == std::string::npos) continue;
        EXPECT_EQ(line.find("#include \"fingerforge/sdk/"), at)
            << e.path().string() << ":" << n << ": a plugin includes a core header: " << line;
      }
    }
  EXPECT_GT(files, 15u);
}

// The digest sees what matters and ignores what does not.
TEST(SdkDigest, CommentsAndSpacingDoNotCountButCodeDoes) {
  EXPECT_EQ(normalized("int a;  // the count\n  double  b; /* m */\n"), normalized("int a;\ndouble b;"));
  EXPECT_NE(normalized("int a;\ndouble b;"), normalized("int a;\nfloat b;"));
  EXPECT_NE(normalized("const char* s = \"a  // b\";"), normalized("const char* s = \"a\";"));
}

}  // namespace
