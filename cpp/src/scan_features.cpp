#include "appld/scan_features.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace appld {

void scanFeatures(const double* ranges, int beams, double range_min, double range_max,
                  const ScanFeatureSpec& spec, double* out) {
  if (spec.bins < 1) throw Error("scan features: bins must be at least 1");
  if (!(spec.clip > 0.0) || !std::isfinite(spec.clip))
    throw Error("scan features: clip must be positive");
  if (beams < spec.bins) {
    throw Error("scan features: " + std::to_string(spec.bins) +
                " bins need at least as many beams, the scan has " + std::to_string(beams));
  }
  for (int b = 0; b < spec.bins; ++b) {
    const int lo = static_cast<int>(static_cast<long long>(b) * beams / spec.bins);
    const int hi = static_cast<int>(static_cast<long long>(b + 1) * beams / spec.bins);
    double m = spec.clip;
    for (int i = lo; i < hi; ++i) {
      const double r = ranges[i];
      if (r >= range_min && r <= range_max) m = std::min(m, r);
    }
    out[b] = std::clamp(m, 0.0, spec.clip) / spec.clip;
  }
}

std::vector<double> scanFeatures(const LaserScan& scan, const ScanFeatureSpec& spec) {
  std::vector<double> out(static_cast<std::size_t>(std::max(spec.bins, 0)));
  scanFeatures(scan.ranges.data(), static_cast<int>(scan.ranges.size()), scan.range_min,
               scan.range_max, spec, out.data());
  return out;
}

}  // namespace appld
