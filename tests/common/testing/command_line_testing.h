// A program's command line parsed in a test as its main parses it (util/command_line.h): the
// options it fills, or the one-line usage error it would print before exiting 2.
#pragma once

#include <string>
#include <vector>

#include "util/command_line.h"

namespace vpr::testing {

// `bind` declares the program's flags on the app (e.g. matcher::AddMatcherFlags); throws UsageError.
template <typename Options>
Options ParseFlags(const std::string& program, void (*bind)(CLI::App&, Options*), std::vector<std::string> args) {
  CLI::App app{"test", program};
  SetUpCommandLine(app);
  Options options;
  bind(app, &options);
  ParseArgs(app, std::move(args));
  return options;
}

// The message of the UsageError `parse()` throws; "(parsed)" when it throws none.
template <typename F>
std::string UsageErrorOf(F&& parse) {
  try {
    parse();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(parsed)";
}

}  // namespace vpr::testing
