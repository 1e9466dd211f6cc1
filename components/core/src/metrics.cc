#include "hx/core/metrics.h"

namespace hx {

Counter& MetricSet::counter(const std::string& name) {
  Counter& c = counters_.emplace_back();
  order_.push_back({name, &c, nullptr});
  return c;
}

Gauge& MetricSet::gauge(const std::string& name) {
  Gauge& g = gauges_.emplace_back();
  order_.push_back({name, nullptr, &g});
  return g;
}

void MetricSet::for_each(const std::function<void(const std::string&, double)>& visit) const {
  for (const Entry& e : order_) visit(e.name, e.counter ? static_cast<double>(e.counter->value()) : e.gauge->value());
}

}  // namespace hx
