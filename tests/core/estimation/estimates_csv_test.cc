// The estimates CSV reads back with the shared CSV reader: documented columns, one row per estimate
// time, empty groups where an estimator has no sample, values bit-exact; the offsets filter's
// groups with one value and one sigma column per offset state.
#include "core/estimation/estimates_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/common/csv.h"

namespace aerosens {
namespace {

EstimateSeries Series(std::vector<double> t, double offset) {
  EstimateSeries s;
  s.t = t;
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (auto* v : {&s.wn, &s.we, &s.wd, &s.airspeed, &s.alpha, &s.beta, &s.cl, &s.cd})
      v->push_back(offset + 0.1 * i);
  }
  return s;
}

TEST(EstimatesCsv, ColumnsRowsAndValuesReadBack) {
  Estimates e;
  e.ekf = Series({0.01, 0.02, 0.03}, 1.0);
  e.ekf_amae = Series({0.01, 0.02, 0.03}, 2.0);
  e.direct = Series({0.0, 0.01, 0.02, 0.03}, 3.0 + 1.0 / 3.0);
  EkfDiagnostics& d = e.ekf_diagnostics;
  for (auto* v : {&d.u, &d.v, &d.w, &d.p, &d.q, &d.r, &d.psi, &d.theta, &d.phi, &d.sigma_wn,
                  &d.sigma_we, &d.sigma_wd}) {
    *v = {7.0, 8.0, 9.0};
  }
  for (auto& v : d.nis) v = {std::numeric_limits<double>::quiet_NaN(), 2.5, 3.5};
  d.rho_kg_m3 = 1.2;
  d.rho_source = "test";

  std::stringstream out;
  WriteEstimatesCsv(e, out);
  CsvReader in(out, "est.csv");
  EXPECT_EQ(in.columns().front(), "t_s");
  EXPECT_EQ(in.columns().size(), 1 + EstimatesCsvColumns(e).size());
  const std::size_t ekf_wn = in.RequireColumn("ekf_wn_m_s");
  const std::size_t direct_wn = in.RequireColumn("direct_wn_m_s");
  const std::size_t nis_gnss = in.RequireColumn("ekf_nis_gnss");
  const std::size_t amae_wd = in.RequireColumn("ekf_amae_wd_m_s");
  in.RequireColumn("ekf_sigma_wd_m_s");
  in.RequireColumn("ekf_theta_rad");
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(in.Double(0), 0.0);
  EXPECT_TRUE(in.IsEmpty(ekf_wn));                   // no EKF estimate at t = 0
  EXPECT_EQ(in.Double(direct_wn), 3.0 + 1.0 / 3.0);  // exact round trip
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(in.Double(ekf_wn), 1.0);
  EXPECT_TRUE(std::isnan(in.Double(nis_gnss)));
  EXPECT_EQ(in.Double(amae_wd), 2.0);
  // The windowed ratio: trailing mean NIS over the group's rows (gnss: 3; the window of 10 s holds
  // every step here), NaN before the first fusion.
  const std::size_t ratio_gnss = in.RequireColumn("ekf_nis_ratio_gnss");
  const std::size_t ratio_airspeed = in.RequireColumn("ekf_nis_ratio_airspeed");
  EXPECT_TRUE(std::isnan(in.Double(ratio_gnss)));
  ASSERT_TRUE(in.Next());
  EXPECT_DOUBLE_EQ(in.Double(ratio_gnss), 2.5 / 3.0);
  EXPECT_DOUBLE_EQ(in.Double(ratio_airspeed), 2.5);
  ASSERT_TRUE(in.Next());
  EXPECT_DOUBLE_EQ(in.Double(ratio_gnss), (2.5 + 3.5) / 2.0 / 3.0);
  int rows = 4;
  while (in.Next()) ++rows;
  EXPECT_EQ(rows, 4);
  bool has_status = false;
  for (const auto& c : in.comments()) has_status |= c.text == "ekf_status: ok";
  EXPECT_TRUE(has_status);
  // Without an offsets filter its groups are empty and there are no offset columns.
  for (const std::string& c : in.columns()) EXPECT_EQ(c.find("ekf_offsets_d"), std::string::npos);
}

TEST(EstimatesCsv, OffsetsFilterColumnsCarryEachOffsetAndItsSigma) {
  Estimates e;
  e.ekf = Series({0.01, 0.02}, 1.0);
  e.ekf_offsets = Series({0.01, 0.02}, 4.0);
  e.ekf_offsets_amae = Series({0.01, 0.02}, 5.0);
  for (auto* v : e.ekf_diagnostics.StateSeries()) *v = {7.0, 8.0};
  for (auto& v : e.ekf_diagnostics.nis) v = {2.0, 3.0};
  e.ekf_offsets_diagnostics.mean_nis.fill(2.9);
  for (const char* name : {"CL0", "CD0"}) {
    OffsetSeries o;
    o.name = name;
    o.prior_sigma = 0.1;
    o.value = {-0.01, -0.02};
    o.sigma = {0.09, 1.0 / 3.0};
    e.offsets.push_back(o);
  }
  std::stringstream out;
  WriteEstimatesCsv(e, out);
  CsvReader in(out, "est.csv");
  EXPECT_EQ(in.columns().size(), 1 + EstimatesCsvColumns(e).size());
  const std::size_t wn = in.RequireColumn("ekf_offsets_wn_m_s");
  const std::size_t amae_wn = in.RequireColumn("ekf_offsets_amae_wn_m_s");
  const std::size_t d_cl0 = in.RequireColumn("ekf_offsets_dCL0");
  const std::size_t d_cd0_sigma = in.RequireColumn("ekf_offsets_dCD0_sigma");
  ASSERT_TRUE(in.Next());
  ASSERT_TRUE(in.Next());
  EXPECT_EQ(in.Double(0), 0.02);
  EXPECT_EQ(in.Double(wn), 4.0 + 0.1);
  EXPECT_EQ(in.Double(amae_wn), 5.0 + 0.1);
  EXPECT_EQ(in.Double(d_cl0), -0.02);
  EXPECT_EQ(in.Double(d_cd0_sigma), 1.0 / 3.0);
  EXPECT_FALSE(in.Next());
  bool has_prior = false, has_nis = false;
  for (const auto& c : in.comments()) {
    has_prior |= c.text == "ekf_offsets_dCL0_prior_sigma: 0.1";
    has_nis |= c.text == "ekf_offsets_mean_nis_accel: 2.9";
  }
  EXPECT_TRUE(has_prior);
  EXPECT_TRUE(has_nis);
}

}  // namespace
}  // namespace aerosens
