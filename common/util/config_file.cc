#include "util/config_file.h"

#include <map>

#include "util/closest_name.h"

namespace vpr {

namespace {

// The subcommand selected deepest on the command line (the root when none).
const CLI::App* SelectedApp(const CLI::App* app) {
  for (;;) {
    const std::vector<CLI::App*> selected = app->get_subcommands();  // those on the command line
    if (selected.empty()) return app;
    app = selected.front();
  }
}

std::vector<std::string> PathOf(const CLI::App* app) {
  std::vector<std::string> path;
  for (; app->get_parent() != nullptr; app = app->get_parent()) path.insert(path.begin(), app->get_name());
  return path;
}

const CLI::Option* LongOption(const CLI::App* app, const std::string& name) {
  for (const CLI::Option* o : app->get_options())
    for (const std::string& l : o->get_lnames())
      if (l == name) return o;
  return nullptr;
}

std::vector<std::string> ConfigurableNames(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app->get_options())
    if (o->get_configurable() && !o->get_group().empty() && o->get_group() != kDeprecatedGroup)
      for (const std::string& l : o->get_lnames()) names.push_back(l);
  return names;
}

}  // namespace

std::string ConfigFile::FileName() const {
  const CLI::Option* config = root_->get_config_ptr();
  return config && !config->results().empty() ? config->results().back() : "?";
}

std::vector<CLI::ConfigItem> ConfigFile::from_config(std::istream& input) const {
  const std::vector<CLI::ConfigItem> items = CLI::ConfigTOML::from_config(input);
  const CLI::App* target = SelectedApp(root_);
  const std::string file = FileName();
  auto fail = [&](const std::string& key, const std::string& why) {
    throw UsageError("config file '" + file + "': key '" + key + "' " + why);
  };
  kept_.clear();
  std::vector<CLI::ConfigItem> out;
  std::map<std::string, size_t> seen;  // key -> times
  for (const CLI::ConfigItem& item : items) {
    if (item.name == "++" || item.name == "--" || !item.parents.empty()) {
      std::string section;
      for (const std::string& p : item.parents) section += (section.empty() ? "" : ".") + p;
      const bool marker = item.name == "++" || item.name == "--";
      throw UsageError("config file '" + file +
                       "': " + (marker ? "[" + section + "]" : "key '" + item.fullname() + "'") +
                       ": sections and dotted keys are not used; give the keys at the top, named like the long flags");
    }
    const std::string& key = item.name;
    if (key == "help" || key == "version" || key == "config") fail(key, "cannot be set in a config file");
    // The subcommand's own flag, else one of the program's (--log-level).
    const CLI::App* owner = target;
    const CLI::Option* option = LongOption(target, key);
    if (!option && target != root_) option = LongOption(owner = root_, key);
    if (!option || !option->get_configurable()) {
      std::vector<std::string> names = ConfigurableNames(target);
      if (target != root_)
        for (const std::string& n : ConfigurableNames(root_)) names.push_back(n);
      const std::string near = ClosestName(key, names);
      fail(key, "is not a flag of " + SelectedCommandName(*target) +
                    (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    if (ordered_.count(key) && owner == root_) {
      for (const std::string& v : item.inputs) kept_.push_back({key, v});
      continue;
    }
    if (++seen[key] > 1) fail(key, "is given twice");
    const bool many = option->get_items_expected_max() > 1;
    if (!many && item.inputs.size() > 1)
      fail(key, "takes one value, got " + std::to_string(item.inputs.size()) + " (a list, or the key repeated)");
    CLI::ConfigItem applied = item;
    applied.parents = PathOf(owner);
    out.push_back(std::move(applied));
  }
  return out;
}

}  // namespace vpr
