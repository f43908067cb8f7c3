// The scan features the context classifier sees, computed here so that training
// (Python, through the C ABI) and deployment (C++) use one definition: the beams are
// split into `bins` equal consecutive angular sectors; each feature is the sector's
// smallest range, where no return (inf, NaN, outside [range_min, range_max]) counts as
// `clip`, clipped to [0, clip] and divided by `clip`, so every feature lies in [0, 1]
// and 1 means open space in that direction.
#pragma once

#include <vector>

#include "appld/laser_scan.hpp"

namespace appld {

struct ScanFeatureSpec {
  int bins = 36;
  double clip = 2.0;  // metres; these defaults reach Python through appld_feature_spec_default
};

// Throws appld::Error when bins < 1, bins exceeds the beam count, or clip <= 0.
APPLD_API void scanFeatures(const double* ranges, int beams, double range_min, double range_max,
                            const ScanFeatureSpec& spec, double* out);

APPLD_API std::vector<double> scanFeatures(const LaserScan& scan, const ScanFeatureSpec& spec);

}  // namespace appld
