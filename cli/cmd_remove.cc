#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "dds/command_wire.h"
#include "util/check.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

// What `vpr remove` is told.
struct RemoveSettings {
  std::vector<std::string> ids;      // --id N, repeatable: references by id (as enrolment and queries report)
  std::vector<std::string> sources;  // --source NAME, repeatable: every reference of the source
  MatcherConnection connection;      // DDS flags, --timeout-ms, --shards

  void Check() const { Ids(); }
  // The ids, parsed; throws naming a malformed one, or when there is nothing to remove.
  std::vector<ReferenceId> Ids() const;
};

std::vector<ReferenceId> RemoveSettings::Ids() const {
  VPR_CHECK(!ids.empty() || !sources.empty(), "nothing to remove: give --id N or --source NAME");
  std::vector<ReferenceId> parsed;
  for (const std::string& text : ids) {
    const std::optional<uint64_t> id = dds::ParseReferenceId(text);
    VPR_CHECK(id.has_value(), "--id '", text, "' is not a reference id (a decimal number above 0)");
    parsed.push_back(*id);
  }
  for (const std::string& source : sources) VPR_CHECK(!source.empty(), "--source needs a name");
  return parsed;
}

int Remove(const RemoveSettings& r) {
  auto c = Connect(r.connection, "", client::RequestTopic::kCommands);
  const client::Millis timeout = r.connection.timeout();
  int not_found = 0;
  for (const ReferenceId id : r.Ids()) {
    const vpr_msgs::msg::Answer a = c->Command("remove", timeout, std::to_string(id));
    if (a.removed() == 0) ++not_found;
    std::printf("reference %llu: %s; database size %llu\n", static_cast<unsigned long long>(id),
                a.removed() > 0 ? "removed" : "no such reference", static_cast<unsigned long long>(a.database_size()));
  }
  for (const std::string& source : r.sources) {
    const vpr_msgs::msg::Answer a = c->Command("remove_source", timeout, source);
    std::printf("source '%s': %llu references removed; database size %llu\n", source.c_str(),
                static_cast<unsigned long long>(a.removed()), static_cast<unsigned long long>(a.database_size()));
  }
  return not_found > 0 ? 1 : 0;
}

}  // namespace

void AddRemoveCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "remove", "remove references (by id, or all of a source) from a running vpr-matcher");
  Explain(app, 
      "Removes references from a running vpr-matcher (every shard), journalled before it answers. "
      "Exit code 1 when some --id named no reference (the others are still removed).");
  auto r = std::make_shared<RemoveSettings>();
  app->add_option("--id", r->ids, "the reference with this id (as enrolment and queries report it)")
      ->type_name("N")
      ->allow_extra_args(false);
  app->add_option("--source", r->sources, "every reference of this source, e.g. a robot's outdated run")
      ->type_name("NAME")
      ->allow_extra_args(false);
  r->connection.Bind(*app);
  app->final_callback([r] { r->Check(); });
  commands.push_back({app, [r] { return Remove(*r); }});
}

}  // namespace vpr::cli
