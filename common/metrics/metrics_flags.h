// --metrics-port and --metrics-bind, bound once for every service (vpr-matcher, vpr-extractor) in
// the help group "Metrics".
#pragma once

#include <CLI/CLI.hpp>

#include "metrics/metrics_endpoint.h"

namespace vpr {

void AddMetricsFlags(CLI::App& app, MetricsOptions* options);

}  // namespace vpr
