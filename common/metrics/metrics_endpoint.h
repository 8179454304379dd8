// One Prometheus /metrics endpoint per process (vpr-matcher and vpr-extractor --metrics-port P;
// docs/deployment.md, "Metrics"), served by prometheus-cpp (Debian prometheus-cpp-dev: a maintained
// HTTP exposer and text format instead of a server of our own). Both services make their metric
// families in registry() and add what they read at scrape time with Add().
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace prometheus {
class Collectable;
class Exposer;
class Registry;
}  // namespace prometheus

namespace vpr {

struct MetricsOptions {
  int port = 0;                    // --metrics-port: TCP port of the /metrics endpoint; 0 = off
  std::string bind = "127.0.0.1";  // --metrics-bind: address it listens on (0.0.0.0: every interface)
  bool enabled() const { return port > 0; }
  // Throws vpr::Error naming the flag.
  void Check() const;
};

// Thread-safety: registry() families and Add may be used from any thread (prometheus-cpp locks).
class MetricsEndpoint {
 public:
  // Starts listening on options.bind:options.port at once (so a port in use fails the start before
  // any slow work); throws vpr::Error naming the address and both flags when it cannot.
  explicit MetricsEndpoint(const MetricsOptions& options);
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  prometheus::Registry& registry() { return *registry_; }
  // Served from now on, for as long as the endpoint serves (it keeps `collectable` alive).
  void Add(std::shared_ptr<prometheus::Collectable> collectable);
  // Stops listening and waits for a scrape in progress, so that what the collectables read may be
  // destroyed; the registry's metrics stay usable. Add is refused after.
  void Close();
  // "127.0.0.1:9464"
  const std::string& address() const { return address_; }

 private:
  std::string address_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::vector<std::shared_ptr<prometheus::Collectable>> added_;
  std::unique_ptr<prometheus::Exposer> exposer_;
};

}  // namespace vpr
