#include "bench_credentials.h"

#include <algorithm>
#include <cstdlib>

#include "util/check.h"

namespace vpr::bench {

namespace {

// make_credentials.sh's three protection options.
std::vector<std::string> Kinds(const std::string& rtps, const std::string& metadata, const std::string& data) {
  return {"--rtps-protection", rtps, "--metadata-protection", metadata, "--data-protection", data};
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

std::string Governance::Describe() const {
  if (!secured) return "-";
  if (script_args.empty()) return "make_credentials.sh defaults";
  std::string out;
  for (size_t i = 1; i < script_args.size(); i += 2) out += (out.empty() ? "" : "/") + script_args[i];
  return out;
}

const std::vector<Governance>& KnownGovernances() {
  static const std::vector<Governance> all = {
      {"unsecured", {}, false},
      {"shipped", {}, true},
      {"sign", Kinds("SIGN", "NONE", "NONE"), true},
      {"rtps", Kinds("ENCRYPT", "NONE", "NONE"), true},
      {"rtps-origin", Kinds("ENCRYPT_WITH_ORIGIN_AUTHENTICATION", "NONE", "NONE"), true},
      {"submessage", Kinds("NONE", "ENCRYPT", "NONE"), true},
      {"submessage-origin", Kinds("NONE", "ENCRYPT_WITH_ORIGIN_AUTHENTICATION", "NONE"), true},
      {"sign-origin+payload", Kinds("NONE", "SIGN_WITH_ORIGIN_AUTHENTICATION", "ENCRYPT"), true},
      {"payload", Kinds("NONE", "NONE", "ENCRYPT"), true},
      {"rtps+payload", Kinds("ENCRYPT", "NONE", "ENCRYPT"), true},
      {"full", Kinds("ENCRYPT", "ENCRYPT", "ENCRYPT"), true},
  };
  return all;
}

std::vector<std::string> KnownGovernanceNames() {
  std::vector<std::string> names;
  for (const Governance& g : KnownGovernances()) names.push_back(g.name);
  return names;
}

const Governance& FindGovernance(const std::string& name) {
  const auto& all = KnownGovernances();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Governance& g) { return g.name == name; });
  if (it == all.end()) {
    std::string known;
    for (const Governance& g : all) known += (known.empty() ? "" : ", ") + g.name;
    Fail("unknown governance '", name, "' (known: ", known, ")");
  }
  return *it;
}

void MakeCredentials(const Governance& governance, const std::string& dir, const std::vector<std::string>& participants) {
  VPR_CHECK(governance.secured, "governance '", governance.name, "' needs no credentials");
  std::string command = "bash " + Quoted(VPR_MAKE_CREDENTIALS);
  for (const std::string& a : governance.script_args) command += " " + Quoted(a);
  command += " " + Quoted(dir);
  for (const std::string& p : participants) command += " " + Quoted(p);
  command += " > " + Quoted(dir + ".log") + " 2>&1";
  VPR_CHECK(std::system(command.c_str()) == 0, "make_credentials.sh failed for governance '", governance.name, "', see ",
            dir, ".log");
}

bool HaveOpenssl() { return std::system("command -v openssl >/dev/null 2>&1") == 0; }

}  // namespace vpr::bench
