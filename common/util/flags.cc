#include "util/flags.h"

#include "util/check.h"

namespace vpr {

Flags::Flags(int argc, char** argv, int first, std::set<std::string> boolean) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      positional_.push_back(arg);
      continue;
    }
    const auto eq = arg.find('=');
    const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    if (eq != std::string::npos) {
      values_.emplace(name, arg.substr(eq + 1));
    } else if (boolean.count(name)) {
      values_.emplace(name, "true");
    } else {
      VPR_CHECK(i + 1 < argc, "flag --", name, " needs a value");
      values_.emplace(name, argv[++i]);
    }
  }
}

bool Flags::Has(const std::string& name) const { return values_.count(name) > 0; }

std::string Flags::String(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string Flags::Required(const std::string& name) const {
  const auto it = values_.find(name);
  VPR_CHECK(it != values_.end(), "missing required flag --", name, " (see --help)");
  return it->second;
}

std::vector<std::string> Flags::All(const std::string& name) const {
  std::vector<std::string> out;
  for (auto [it, end] = values_.equal_range(name); it != end; ++it) out.push_back(it->second);
  return out;
}

int Flags::Int(const std::string& name, int fallback) const {
  if (!Has(name)) return fallback;
  const std::string v = String(name, "");
  try {
    size_t used = 0;
    const int x = std::stoi(v, &used);
    if (used == v.size()) return x;
  } catch (const std::logic_error&) {
  }
  Fail("flag --", name, ": '", v, "' is not an integer");
}

double Flags::Double(const std::string& name, double fallback) const {
  if (!Has(name)) return fallback;
  const std::string v = String(name, "");
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::logic_error&) {
  }
  Fail("flag --", name, ": '", v, "' is not a number");
}

void Flags::AllowOnly(const std::set<std::string>& known) const {
  for (const auto& [name, value] : values_)
    VPR_CHECK(known.count(name), "unknown flag --", name, " (see --help)");
}

}  // namespace vpr
