#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "appld/dwa/dwa_config.hpp"
#include "appld/eband/eband_config.hpp"

namespace {

// A value strictly inside each parameter's bounds, different for every parameter (an
// integer one stays whole), so a field wired to the wrong member shows in a round trip.
std::vector<double> interior(const std::vector<appld::ParamSpec>& spec) {
  std::vector<double> v;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const double f = 0.2 + 0.6 * static_cast<double>(i + 1) / static_cast<double>(spec.size() + 1);
    double x = spec[i].lower + f * (spec[i].upper - spec[i].lower);
    if (spec[i].integer) x = std::round(x);
    v.push_back(x);
  }
  return v;
}

std::string errorOf(const std::vector<appld::ParamSpec>& spec, const std::vector<double>& v) {
  try {
    appld::validateParams(spec, v);
  } catch (const appld::Error& e) {
    return e.what();
  }
  return "";
}

template <typename P>
void checkSpace(const std::vector<appld::ParamSpec>& spec) {
  EXPECT_EQ(P().toVector(), appld::defaultParams(spec));
  const std::vector<double> v = interior(spec);
  EXPECT_EQ(P::fromVector(v).toVector(), v);
  const P d;
  EXPECT_EQ(P::fromVector(d.toVector()).toVector(), d.toVector());
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const appld::ParamSpec& p = spec[i];
    EXPECT_GE(p.default_value, p.lower) << p.name;
    EXPECT_LE(p.default_value, p.upper) << p.name;
    for (const double bad : {p.lower - 0.5, p.upper + 0.5, std::nan("")}) {
      std::vector<double> w = v;
      w[i] = bad;
      EXPECT_THROW(P::fromVector(w), appld::Error) << p.name;
      EXPECT_NE(errorOf(spec, w).find(p.name), std::string::npos) << p.name;
    }
    if (p.integer) {
      std::vector<double> w = v;
      w[i] += 0.5;
      EXPECT_NE(errorOf(spec, w).find("must be an integer"), std::string::npos) << p.name;
    }
  }
  std::vector<double> short_v = v;
  short_v.pop_back();
  EXPECT_NE(errorOf(spec, short_v).find("expected " + std::to_string(spec.size())),
            std::string::npos);
}

}  // namespace

TEST(ParamSpace, DwaTableDrivesSpecDefaultsAndVectors) {
  const auto& spec = appld::dwa::dwaParamSpec();
  ASSERT_EQ(spec.size(), 8u);
  checkSpace<appld::dwa::DwaParams>(spec);
  EXPECT_EQ(appld::dwa::DwaParams().toVector(),
            (std::vector<double>{0.5, 1.57, 6, 20, 0.1, 0.75, 1.0, 0.30}));
  EXPECT_TRUE(spec[2].integer && spec[3].integer);
  // Each name's value lands in its own member.
  const std::vector<double> v = interior(spec);
  const auto p = appld::dwa::DwaParams::fromVector(v);
  EXPECT_EQ((std::vector<double>{p.max_vel_x, p.max_vel_theta, static_cast<double>(p.vx_samples),
                                 static_cast<double>(p.vtheta_samples), p.occdist_scale,
                                 p.pdist_scale, p.gdist_scale, p.inflation_radius}),
            v);
}

TEST(ParamSpace, EbandTableDrivesSpecDefaultsAndVectors) {
  const auto& spec = appld::eband::ebandParamSpec();
  ASSERT_EQ(spec.size(), 5u);
  checkSpace<appld::eband::EbandParams>(spec);
  EXPECT_EQ(appld::eband::EbandParams().toVector(),
            (std::vector<double>{0.75, 1.0, 1.0, 2.0, 10.0}));
  const std::vector<double> v = interior(spec);
  const auto p = appld::eband::EbandParams::fromVector(v);
  EXPECT_EQ((std::vector<double>{p.max_vel_lin, p.max_vel_th, p.eband_internal_force_gain,
                                 p.eband_external_force_gain, p.costmap_weight}),
            v);
}
