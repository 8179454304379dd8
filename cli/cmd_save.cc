#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

int Save(const MatcherConnection& connection) {
  const client::Millis timeout = connection.timeout();
  auto c = Connect(connection, "", client::RequestTopic::kCommands);
  client::Collected all = c->WaitAnswers(c->SendCommand("save", "", timeout), timeout);
  client::CheckCommandAnswers(all, timeout);  // throws on any refusal, or a shard that did not answer
  std::sort(all.answers.begin(), all.answers.end(),
            [](const vpr_msgs::msg::Answer& a, const vpr_msgs::msg::Answer& b) { return a.shard_index() < b.shard_index(); });
  for (const vpr_msgs::msg::Answer& a : all.answers)
    std::printf("matcher '%s' saved its database (%llu references)\n", a.matcher_id().c_str(),
                static_cast<unsigned long long>(a.database_size()));
  return 0;
}

}  // namespace

void AddSaveCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "save", "ask a running vpr-matcher (every shard) to write its database file now");
  auto connection = std::make_shared<MatcherConnection>();
  connection->Bind(*app);
  commands.push_back({app, [connection] { return Save(*connection); }});
}

}  // namespace vpr::cli
