#include "metrics/metrics_endpoint.h"

#include <prometheus/collectable.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>

#include <exception>

#include "util/check.h"

namespace vpr {

void MetricsOptions::Check() const {
  VPR_CHECK(port >= 0 && port <= 65535, "--metrics-port must be in [0, 65535] (0 = off), got ", port);
  VPR_CHECK(!bind.empty(), "--metrics-bind is empty (an address such as 127.0.0.1 or 0.0.0.0)");
}

MetricsEndpoint::MetricsEndpoint(const MetricsOptions& options)
    : address_(options.bind + ":" + std::to_string(options.port)), registry_(std::make_shared<prometheus::Registry>()) {
  options.Check();
  VPR_CHECK(options.enabled(), "metrics endpoint: --metrics-port is 0 (off)");
  try {
    // Two threads: a scrape is served while another one is still being written.
    exposer_ = std::make_unique<prometheus::Exposer>(address_, 2);
  } catch (const std::exception& e) {
    Fail("cannot serve metrics on ", address_, " (--metrics-port, --metrics-bind): ", e.what());
  }
  exposer_->RegisterCollectable(registry_);
}

MetricsEndpoint::~MetricsEndpoint() { Close(); }

void MetricsEndpoint::Close() {
  exposer_.reset();  // its destructor stops the HTTP threads: no scrape runs once it returns
}

void MetricsEndpoint::Add(std::shared_ptr<prometheus::Collectable> collectable) {
  VPR_CHECK(exposer_ != nullptr, "metrics endpoint ", address_, ": closed");
  exposer_->RegisterCollectable(collectable);
  added_.push_back(std::move(collectable));
}

}  // namespace vpr
