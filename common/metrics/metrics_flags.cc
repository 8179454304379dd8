#include "metrics/metrics_flags.h"

#include "util/flag_checks.h"

namespace vpr {

void AddMetricsFlags(CLI::App& app, MetricsOptions* o) {
  app.add_option("--metrics-port", o->port, "serve Prometheus metrics on http://BIND:P/metrics; 0 = off")
      ->type_name("P")
      ->check(InRange(0, 65535))
      ->group("Metrics");
  app.add_option("--metrics-bind", o->bind, "address the metrics listen on (0.0.0.0 = every interface)")
      ->type_name("ADDR")
      ->group("Metrics");
}

}  // namespace vpr
