// The fixture of the RequestHandler tests: a handler over a real in-memory database (V=16, K=4),
// its log captured, and one-line helpers that build requests as clients do.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "matcher_test_support.h"
#include "request_handler.h"
#include "request_wire.h"
#include "testing/test_support.h"
#include "util/log.h"

namespace vpr::matcher {

using matcher_testing::ExpectedShard;
using matcher_testing::ExpectedTopK;
using matcher_testing::Perturbed;
using matcher_testing::RandomDescriptor;

constexpr int kV = 16;
constexpr int kK = 4;

class RequestHandlerTest : public ::testing::Test {
 protected:
  explicit RequestHandlerTest(std::string snapshot = "", ShardIdentity shard = {})
      : logger_({"vpr-matcher", "unit"},
                [this](const LogRecord& r) {
                  std::lock_guard<std::mutex> lock(log_mutex_);
                  log_.push_back(std::string(ToString(r.level)) + ": " + r.message);
                },
                {[] { return std::chrono::system_clock::time_point(); }, [this] { return now_; }}) {
    DatabaseOptions o{"1234abcd", kV, kK, 1};
    database_ = CreateDatabase(o);
    writer_ = std::make_unique<DatabaseWriter>(*database_, snapshot);
    HandlerOptions h;
    h.matcher_id = "unit";
    h.default_top_k = 3;
    h.decision.decide_on = DecisionVariable::kCosine;
    h.decision.threshold = 0.6f;
    h.shard = shard;
    h.log = &logger_;
    handler_ = std::make_unique<RequestHandler>(VocabularyIdentity{"1234abcd", kV, kK}, *database_, *writer_, h);
  }

  // One ENROL (or MAP) request through HandleEnrolments, as the dispatcher hands over a lone one.
  vpr_msgs::msg::Answer HandleOne(vpr_msgs::msg::Descriptor m) {
    std::vector<ReceivedDescriptor> batch(1);
    batch[0].request = std::move(m);
    batch[0].received = Clock::now();
    return handler_->HandleEnrolments(batch).front();
  }
  vpr_msgs::msg::Answer Enrol(const VladDescriptor& d, const std::string& source, int64_t frame, uint64_t seq = 1) {
    vpr_msgs::msg::Descriptor m = client::EnrolmentMessage(d, "1234abcd", {source, frame, 42, source + "#" + std::to_string(frame)});
    m.client_id("c1");
    m.sequence_number(seq);
    return HandleOne(std::move(m));
  }
  // As the service does: only a descriptor this shard takes is handled; nullopt for the others.
  std::optional<vpr_msgs::msg::Answer> Offer(const VladDescriptor& d, const std::string& source, int64_t frame) {
    vpr_msgs::msg::Descriptor m = client::EnrolmentMessage(d, "1234abcd", {source, frame, 0, ""});
    if (!handler_->IsMine(m)) return std::nullopt;
    return HandleOne(std::move(m));
  }
  vpr_msgs::msg::Answer Query(const VladDescriptor& d, const client::QueryOptions& o, uint64_t seq = 1) {
    vpr_msgs::msg::Descriptor m = client::QueryMessage(d, "1234abcd", o, {"q", 0, 0, ""});
    m.client_id("c2");
    m.sequence_number(seq);
    return handler_->HandleQuery(m, Clock::now());
  }
  vpr_msgs::msg::Answer Run(const std::string& command, const std::string& argument = "") {
    vpr_msgs::msg::Command c = client::CommandMessage(command, argument);
    c.client_id("op");
    c.sequence_number(77);
    return handler_->HandleCommand(c, Clock::now());
  }

  // The handler's log: "level: message" lines, at the steady time now_ (for the repeat windows).
  std::mutex log_mutex_;
  std::vector<std::string> log_;
  std::chrono::steady_clock::time_point now_;
  Logger logger_;
  std::unique_ptr<ReferenceDatabase> database_;
  std::unique_ptr<DatabaseWriter> writer_;
  std::unique_ptr<RequestHandler> handler_;
};

}  // namespace vpr::matcher
