// `fingerforge plugins`: what the registry found, and what it refused and why.
#include "common.hpp"
#include "fingerforge/registry.hpp"
#include "fingerforge/sdk/engine.hpp"

namespace ff::cli {

Command add_plugins_command(CLI::App& app) {
  auto* sub = app.add_subcommand("plugins", "List the plugins found (engines, finger generators, optimizers) and the refused ones");
  auto json = std::make_shared<bool>(false);
  sub->add_flag("--json", *json, "Print one JSON object on stdout");
  return {sub, [json] {
            const Registry& reg = Registry::global();
            if (*json) {
              nlohmann::json out{{"plugins", nlohmann::json::array()}, {"refused", nlohmann::json::array()}};
              for (const auto& p : reg.plugins()) {
                nlohmann::json j{{"kind", to_string(p.kind)}, {"name", p.name}, {"version", p.version},
                                 {"description", p.description}, {"capabilities", p.capabilities},
                                 {"aliases", p.aliases}, {"interface_version", interface_version(p.kind)},
                                 {"path", p.path.string()}};
                if (p.kind == PluginKind::Engine) j["default_settings"] = reg.create<Engine>(p.name)->default_settings();
                out["plugins"].push_back(j);
              }
              for (const auto& r : reg.refusals()) out["refused"].push_back({{"path", r.path.string()}, {"reason", r.reason}});
              std::cout << out.dump(2) << '\n';
              return kExitOk;
            }
            std::cout << "plugins found: " << reg.plugins().size() << '\n';
            for (const auto& p : reg.plugins()) {
              std::cout << "  " << to_string(p.kind) << "  " << p.name << "  " << p.version << "  — " << p.description << '\n';
              if (!p.aliases.empty()) {
                std::cout << "      also:";
                for (const auto& a : p.aliases) std::cout << ' ' << a;
                std::cout << '\n';
              }
              std::cout << "      " << to_string(p.kind) << " interface " << interface_version(p.kind) << ", capabilities:";
              for (const auto& c : p.capabilities) std::cout << ' ' << c;
              if (p.kind == PluginKind::Engine) {
                std::cout << "\n      settings (defaults):";
                for (const auto& [k, v] : reg.create<Engine>(p.name)->default_settings()) std::cout << ' ' << k << '=' << v;
              }
              std::cout << "\n      path: " << p.path.string() << '\n';
            }
            if (!reg.refusals().empty()) {
              std::cout << "refused: " << reg.refusals().size() << '\n';
              for (const auto& r : reg.refusals()) std::cout << "  " << r.path.string() << ": " << r.reason << '\n';
            }
            std::cout << "search path:";
            for (const auto& d : Registry::default_search_path()) std::cout << ' ' << d.string();
            std::cout << '\n';
            return kExitOk;
          }};
}

}  // namespace ff::cli
