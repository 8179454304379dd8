// Governance choices the benchmarks compare and the credentials they need, made by
// deploy/security/make_credentials.sh at start (docs/security.md, "Governance").
#pragma once

#include <string>
#include <vector>

namespace vpr::bench {

// One governance choice: the script's protection options, or none at all.
struct Governance {
  std::string name;                      // how the tables and --governances name it
  std::vector<std::string> script_args;  // make_credentials.sh options; empty with `secured` = its defaults (shipped)
  bool secured = true;                   // false: no DDS-Security at all (the ratios' baseline)
  std::string Describe() const;          // what the protection options say, for the tables
};

// Every choice the benchmarks know: "unsecured", "shipped" (the script's defaults), and the alternatives.
const std::vector<Governance>& KnownGovernances();
std::vector<std::string> KnownGovernanceNames();
// Throws vpr::Error naming `name` and the known ones when it is not known.
const Governance& FindGovernance(const std::string& name);

// Runs make_credentials.sh for `governance` into `dir` with `participants` ("NAME:ROLE"); its output
// goes to DIR.log. Throws vpr::Error naming that log when the script fails.
void MakeCredentials(const Governance& governance, const std::string& dir, const std::vector<std::string>& participants);

// true when openssl (which the script needs) is on PATH.
bool HaveOpenssl();

}  // namespace vpr::bench
