// Minimal command-line flags: "--name value", "--name=value", boolean "--name", and positionals.
// Unknown or missing flags are errors, so a typo never silently falls back to a default.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace vpr {

class Flags {
 public:
  // `boolean` names flags that take no value.
  Flags(int argc, char** argv, int first, std::set<std::string> boolean = {});

  bool Has(const std::string& name) const;
  std::string String(const std::string& name, const std::string& fallback) const;
  std::string Required(const std::string& name) const;
  std::vector<std::string> All(const std::string& name) const;  // repeated flag
  int Int(const std::string& name, int fallback) const;
  double Double(const std::string& name, double fallback) const;
  bool Bool(const std::string& name) const { return Has(name); }
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws naming the first flag not in `known`.
  void AllowOnly(const std::set<std::string>& known) const;

 private:
  std::multimap<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace vpr
