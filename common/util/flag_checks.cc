#include "util/flag_checks.h"

#include <algorithm>
#include <filesystem>

namespace vpr {

namespace fs = std::filesystem;

CLI::Validator InRange(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& value) -> std::string {
        long long v = 0;
        size_t used = 0;
        try {
          v = std::stoll(value, &used);
        } catch (const std::logic_error&) {
          used = 0;
        }
        if (used == 0 || used != value.size()) return "'" + value + "' is not an integer (" + range + ")";
        if (v < lo || v > hi) return value + " is outside " + range;
        return "";
      },
      "", "range");
}

CLI::Validator OneOf(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names, list](std::string& value) -> std::string {
        for (const std::string& n : names)
          if (value == n) return "";
        return "'" + value + "' is not one of " + list;
      },
      "", "one of");
}

CLI::Validator OutputFile() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value.empty()) return "empty file name";
        const fs::path p(value);
        std::error_code ec;
        if (fs::is_directory(p, ec)) return "'" + value + "' is a folder, not a file";
        const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
        if (!fs::is_directory(folder, ec)) return "folder '" + folder.string() + "' does not exist";
        return "";
      },
      "", "output file");
}

CLI::Validator OutputFolder() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value.empty()) return "empty folder name";
        std::error_code ec;
        fs::path p = fs::absolute(fs::path(value), ec);
        while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
        if (!fs::is_directory(p, ec)) return "'" + p.string() + "' is not a folder, so '" + value + "' cannot be made";
        return "";
      },
      "", "output folder");
}

CLI::Validator InputFile() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::error_code ec;
        if (fs::is_regular_file(value, ec)) return "";
        return fs::exists(value, ec) ? "'" + value + "' is not a file" : "file '" + value + "' not found";
      },
      "", "input file");
}

CLI::Validator InputFolder() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::error_code ec;
        if (fs::is_directory(value, ec)) return "";
        return fs::exists(value, ec) ? "'" + value + "' is not a folder" : "folder '" + value + "' not found";
      },
      "", "input folder");
}

}  // namespace vpr
