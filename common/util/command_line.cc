#include "util/command_line.h"

#include <cstdio>
#include <map>
#include <sstream>

#include "util/closest_name.h"
#include "util/config_file.h"
#include "util/flag_checks.h"
#include "util/build_info.h"

namespace vpr {

namespace {

// `text` broken into lines of at most `width` characters at spaces (CLI11 indents each new line).
std::string Wrapped(const std::string& text, size_t width) {
  std::string out, line;
  std::istringstream words(text);
  for (std::string word; words >> word;) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

// Deprecated names are in kDeprecatedGroup, which --help leaves out (a hidden CLI11 option, group
// "", would lose its name in CLI11's own error messages).
bool Repeatable(const CLI::Option* opt) { return opt->get_type_size() != 0 && opt->get_items_expected_max() > 1; }

// Help lines "  --domain N    DDS domain id (default 0)": the value's name, the default after the
// description, no validator text, long descriptions wrapped.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() { column_width(kColumn); }

  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    if (opt->get_type_size() == 0) return "";  // a switch
    std::string type = opt->get_type_name();
    type = type.substr(0, type.find(':'));
    std::string out = type.empty() ? "" : " " + type;
    if (Repeatable(opt)) out += " ...";
    if (opt->get_required()) out += " (required)";
    return out;
  }

  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string d = opt->get_description();
    const std::string& def = opt->get_default_str();
    if (opt->get_type_size() != 0 && !def.empty() && def != "[]" && def != "\"\"") d += " (default " + def + ")";
    if (Repeatable(opt)) d += " (repeatable)";
    return Wrapped(d, kWidth - kColumn);
  }

  // A subcommand in its parent's list: the first line of its description (Explain adds the rest).
  std::string make_subcommand(const CLI::App* sub) const override {
    std::stringstream out;
    const std::string& d = sub->get_description();
    CLI::detail::format_help(out, sub->get_display_name(true), d.substr(0, d.find('\n')), column_width_);
    return out.str();
  }

  std::string make_group(std::string group, bool is_positional, std::vector<const CLI::Option*> opts) const override {
    if (group == kDeprecatedGroup) return "";
    return CLI::Formatter::make_group(std::move(group), is_positional, std::move(opts));
  }

 private:
  static constexpr size_t kColumn = 32, kWidth = 120;
};

const char* kFooter =
    "--config FILE: a TOML file with one key per long flag (top-k = 3, half-precision = true,\n"
    "include-source = [\"a\", \"b\"]); flags on the command line override it.\n"
    "Exit status: 0 success, 1 error, 2 bad usage (flags, values, config file).";
const char* kCommandFooter =
    "The program's --log-level LEVEL and --version work after the command too.\n"
    "--config FILE: a TOML file with one key per long flag (top-k = 3, include-source = [\"a\", \"b\"]);\n"
    "flags on the command line override it.\n"
    "Exit status: 0 success, 1 error, 2 bad usage (flags, values, config file).";

template <typename App>  // CLI::App or const CLI::App
App* Root(App* app) {
  while (app->get_parent() != nullptr) app = app->get_parent();
  return app;
}

const CLI::App* Selected(const CLI::App* app) {
  for (;;) {
    const std::vector<CLI::App*> selected = app->get_subcommands();
    if (selected.empty()) return app;
    app = selected.front();
  }
}

// The long names (with "--") a user could have meant on `app`'s command line: its own flags and,
// through fallthrough, its parents'.
std::vector<std::string> KnownFlags(const CLI::App* app) {
  std::vector<std::string> names;
  for (; app != nullptr; app = app->get_parent())
    for (const CLI::Option* o : app->get_options())
      if (!o->get_group().empty() && o->get_group() != kDeprecatedGroup)
        for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  return names;
}

std::vector<std::string> CommandNames(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::App* s : app->get_subcommands([](const CLI::App*) { return true; })) names.push_back(s->get_name());
  return names;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s;
}

// The first argument no flag or subcommand took, as the error to report; empty when there is none.
std::string ExtrasError(const CLI::App& app) {
  const std::vector<std::string> extras = app.remaining(true);
  if (extras.empty()) return "";
  const CLI::App* selected = Selected(&app);
  for (const std::string& arg : extras) {
    if (arg.size() < 2 || arg[0] != '-' || arg == "--") continue;
    const std::string name = arg.substr(0, arg.find('='));
    const std::string near = ClosestName(name, KnownFlags(selected));
    return "unknown option " + name + (near.empty() ? "" : " (did you mean " + near + "?)");
  }
  const std::string& arg = extras.front();
  if (selected->get_subcommands([](const CLI::App*) { return true; }).size() > 0) {
    const std::string near = ClosestName(arg, CommandNames(selected));
    return "unknown command '" + arg + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)");
  }
  return "unexpected argument '" + arg + "'";
}

// CLI11's message, reworded where it is obscure.
std::string Reworded(const CLI::ParseError& e, const CLI::App& app) {
  const std::string what = e.what();
  // "Could not convert: --rerank-weight = abc" (a value no number; integers are InRange's).
  const std::string unconverted = "Could not convert: ";
  if (dynamic_cast<const CLI::ConversionError*>(&e) && what.rfind(unconverted, 0) == 0 &&
      what.find(" = ") != std::string::npos) {
    const size_t eq = what.find(" = ");
    const std::string name = what.substr(unconverted.size(), eq - unconverted.size());
    return name + ": '" + what.substr(eq + 3) + "' is not a number";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) && what.find(" missing") != std::string::npos)
    return what.substr(0, what.find(':')) + " needs a value";
  if (dynamic_cast<const CLI::RequiredError*>(&e) && what.find("subcommand is required") != std::string::npos) {
    const CLI::App* selected = Selected(&app);
    return "give a command: " + Join(CommandNames(selected));
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e) && what.size() > 12 &&
      what.compare(what.size() - 12, 12, " is required") == 0)
    return (what[0] == '-' ? "missing required flag " : "missing ") + what.substr(0, what.size() - 12);
  return what;
}

}  // namespace

void SetUpCommandLine(CLI::App& app) {
  app.formatter(std::make_shared<HelpFormatter>());
  app.config_formatter(std::make_shared<ConfigFile>(&app));
  app.option_defaults()->always_capture_default();
  // Unknown flags are collected, not thrown at once: ParseArgs names the first with a suggestion.
  app.allow_extras(true);
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_help_flag("-h,--help", "print this help and exit");
  const std::string program = app.get_name();
  app.set_version_flag(
      "--version", [program] { return VersionLine(program); },
      "print the version, the build type and whether -march=native was used, and exit");
  app.set_config("--config", "", "read flags from this TOML/INI file (see below)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile);
  app.add_option_function<std::string>(
         "--log-level", [](const std::string& level) { ProcessLog().SetLevel(ParseLogLevel(level)); },
         "least severe log lines written: error, warn, info or debug")
      ->type_name("LEVEL")
      ->default_str(ToString(LogLevel::kInfo))
      ->check(OneOf({"error", "warn", "info", "debug"}));
  app.footer(kFooter);
  ProcessLog().SetProgram(program);
}

CLI::App* AddCommand(CLI::App& parent, const std::string& name, const std::string& description) {
  CLI::App* sub = parent.add_subcommand(name, description);
  sub->fallthrough();  // the program's --version, --log-level work after the subcommand too
  sub->footer(kCommandFooter);
  // CLI11 reads config files for the root only: this --config hands the file to the root's, whose
  // reader (ConfigFile) applies the keys to the selected subcommand.
  CLI::App* root = Root(&parent);
  sub->add_option_function<std::string>(
         "--config", [root](const std::string& file) { root->get_config_ptr()->add_result(file); },
         "read flags from this TOML/INI file (see below)")
      ->type_name("FILE")
      ->check(CLI::ExistingFile)
      ->configurable(false)
      ->trigger_on_parse();
  return sub;
}

void Explain(CLI::App* command, const std::string& text) {
  command->description(command->get_description() + "\n" + Wrapped(text, 118));
}

void ParseArgs(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes them from the back
  std::string error;
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    throw;
  } catch (const CLI::CallForAllHelp&) {
    throw;
  } catch (const CLI::CallForVersion&) {
    throw;
  } catch (const CLI::ParseError& e) {
    error = Reworded(e, app);
  } catch (const Error& e) {  // Options::Check in a final callback, a config file (ConfigFile)
    error = e.what();
  }
  // -h anywhere wins over any other problem of the command line.
  if (!error.empty())
    for (const CLI::App* a = &app; a != nullptr;
         a = a->get_subcommands().empty() ? nullptr : a->get_subcommands().front())
      if (a->get_help_ptr() != nullptr && a->get_help_ptr()->count() > 0) throw CLI::CallForHelp();
  // A misspelt flag first: it is usually why a required one is missing.
  const std::string extras = ExtrasError(app);
  if (!extras.empty()) throw UsageError(extras);
  if (!error.empty()) throw UsageError(error);
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  try {
    ParseArgs(app, std::move(args));
    return std::nullopt;
  } catch (const CLI::ParseError& e) {  // help or version
    return app.exit(e);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\nrun with --help for usage\n", SelectedCommandName(app).c_str(), e.what());
    return kExitUsage;
  }
}

int RunMain(CLI::App& app, int argc, char** argv, const std::function<int()>& run) {
  if (const std::optional<int> exit = ParseCommandLine(app, argc, argv)) return *exit;
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return kExitError;
  }
}

std::string SelectedCommandName(const CLI::App& app) {
  const CLI::App* a = Selected(Root(&app));
  // The deepest selected one of `app`'s tree, named from the root down.
  std::string name;
  for (; a != nullptr; a = a->get_parent()) name = a->get_name() + (name.empty() ? "" : " " + name);
  return name;
}

void KeepInOrder(CLI::App& app, const std::vector<std::string>& names) {
  const auto config = std::dynamic_pointer_cast<ConfigFile>(app.get_config_formatter());
  VPR_CHECK(config != nullptr, "KeepInOrder needs SetUpCommandLine first");
  config->KeepInOrder(names);
}

std::vector<GivenValue> ValuesInOrder(const CLI::App& app, const std::vector<std::string>& names) {
  std::vector<GivenValue> out;
  std::map<const CLI::Option*, size_t> taken;  // results of each option used so far
  for (const CLI::Option* o : app.parse_order()) {
    const std::string name = o->get_lnames().empty() ? "" : o->get_lnames().front();
    if (std::find(names.begin(), names.end(), name) == names.end()) continue;
    const size_t i = taken[o]++;
    if (i < o->results().size()) out.push_back({name, o->results()[i]});
  }
  if (!out.empty()) return out;
  const auto config = std::dynamic_pointer_cast<ConfigFile>(app.get_config_formatter());
  if (config)
    for (const GivenValue& v : config->kept())
      if (std::find(names.begin(), names.end(), v.name) != names.end()) out.push_back(v);
  return out;
}

void Deprecate(CLI::Option* alias, const std::string& current) {
  const std::string name = "--" + alias->get_lnames().front();
  alias->group(kDeprecatedGroup)->each([name, current](const std::string&) {
    LogWarn(name, " is deprecated and will be removed: use ", current);
  });
}

}  // namespace vpr
