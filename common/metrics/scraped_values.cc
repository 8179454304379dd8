#include "metrics/scraped_values.h"

#include <prometheus/client_metric.h>

namespace vpr {

ScrapedValues::ScrapedValues(std::vector<std::pair<std::string, std::string>> constant_labels)
    : constant_labels_(std::move(constant_labels)) {}

void ScrapedValues::AddFamily(const std::string& name, const std::string& help, prometheus::MetricType type,
                              std::function<std::vector<ScrapedSample>()> read) {
  std::lock_guard<std::mutex> lock(mutex_);
  families_.push_back(Family{name, help, type, std::move(read)});
}

void ScrapedValues::AddGauge(const std::string& name, const std::string& help, std::function<double()> read) {
  AddFamily(name, help, prometheus::MetricType::Gauge, [read = std::move(read)] {
    return std::vector<ScrapedSample>{ScrapedSample{{}, read()}};
  });
}

void ScrapedValues::AddCounter(const std::string& name, const std::string& help, std::function<double()> read) {
  AddFamily(name, help, prometheus::MetricType::Counter, [read = std::move(read)] {
    return std::vector<ScrapedSample>{ScrapedSample{{}, read()}};
  });
}

std::vector<prometheus::MetricFamily> ScrapedValues::Collect() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<prometheus::MetricFamily> out;
  out.reserve(families_.size());
  for (const Family& f : families_) {
    prometheus::MetricFamily family;
    family.name = f.name;
    family.help = f.help;
    family.type = f.type;
    for (const ScrapedSample& s : f.read()) {
      prometheus::ClientMetric metric;
      for (const auto& [name, value] : constant_labels_) metric.label.push_back({name, value});
      for (const auto& [name, value] : s.labels) metric.label.push_back({name, value});
      if (f.type == prometheus::MetricType::Counter) {
        metric.counter.value = s.value;
      } else {
        metric.gauge.value = s.value;
      }
      family.metric.push_back(std::move(metric));
    }
    out.push_back(std::move(family));
  }
  return out;
}

}  // namespace vpr
