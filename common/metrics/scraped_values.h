// Metrics whose values are read when Prometheus scrapes, through callbacks, instead of being kept up
// to date by the code they describe: a database size, a queue's fill, counters another object
// already keeps. Costs nothing between scrapes and is never stale.
#pragma once

#include <prometheus/collectable.h>
#include <prometheus/metric_family.h>

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace vpr {

// One sample of a family: its labels (besides the family's constant ones) and value.
struct ScrapedSample {
  std::vector<std::pair<std::string, std::string>> labels;
  double value = 0;
};

// Thread-safety: Add* and Collect may run on any threads at once.
class ScrapedValues : public prometheus::Collectable {
 public:
  // `constant_labels` go on every sample (e.g. {"matcher", id}).
  explicit ScrapedValues(std::vector<std::pair<std::string, std::string>> constant_labels = {});

  // A family of samples read by `read` at each scrape (per-source counters, parts of a size).
  // `type`: prometheus::MetricType::Gauge or ::Counter. `read` runs on the exposer's thread.
  void AddFamily(const std::string& name, const std::string& help, prometheus::MetricType type,
                 std::function<std::vector<ScrapedSample>()> read);
  // One unlabelled sample.
  void AddGauge(const std::string& name, const std::string& help, std::function<double()> read);
  void AddCounter(const std::string& name, const std::string& help, std::function<double()> read);

  std::vector<prometheus::MetricFamily> Collect() const override;

 private:
  struct Family {
    std::string name, help;
    prometheus::MetricType type;
    std::function<std::vector<ScrapedSample>()> read;
  };
  const std::vector<std::pair<std::string, std::string>> constant_labels_;
  mutable std::mutex mutex_;
  std::vector<Family> families_;
};

}  // namespace vpr
