// The metric table: the one list of the per-run, per-estimator metrics of aerosens. Every place that
// names, orders, labels or formats metrics reads it: the metrics' NaN fill, the run JSON, `aerosens
// run`'s table, the sweep's results.csv schema, the study model and the reports. Adding a metric is
// a field in WindMetrics (core/metrics/metrics.h), its computation in ComputeWindMetrics, and a row
// here.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/metrics/metrics.h"

namespace aerosens {

struct MetricInfo {
  std::string_view name;   // JSON key and results.csv column
  std::string_view unit;   // "m/s", "deg", or "" (dimensionless)
  std::string_view label;  // for tables and figures
  int digits;              // decimals shown in tables
  double WindMetrics::*field;
};

// In the order of results.csv and the run JSON (docs/file-formats.md).
inline constexpr std::array<MetricInfo, 55> kMetrics = {{
    {"rmse_hspeed", "m/s", "horizontal speed RMSE", 3, &WindMetrics::rmse_hspeed},
    {"rmse_hdir_deg", "deg", "direction RMSE", 2, &WindMetrics::rmse_hdir_deg},
    {"rmse_vertical", "m/s", "vertical RMSE", 3, &WindMetrics::rmse_vertical},
    {"rmse_profile_hspeed", "m/s", "horizontal speed RMSE vs profile", 3,
     &WindMetrics::rmse_profile_hspeed},
    {"rmse_profile_hdir_deg", "deg", "direction RMSE vs profile", 2,
     &WindMetrics::rmse_profile_hdir_deg},
    {"rmse_profile_vertical", "m/s", "vertical RMSE vs profile", 3,
     &WindMetrics::rmse_profile_vertical},
    {"rmse_hspeed_all", "m/s", "horizontal speed RMSE (whole run)", 3,
     &WindMetrics::rmse_hspeed_all},
    {"rmse_hdir_deg_all", "deg", "direction RMSE (whole run)", 2, &WindMetrics::rmse_hdir_deg_all},
    {"rmse_vertical_all", "m/s", "vertical RMSE (whole run)", 3, &WindMetrics::rmse_vertical_all},
    {"rmse_profile_hspeed_all", "m/s", "horizontal speed RMSE vs profile (whole run)", 3,
     &WindMetrics::rmse_profile_hspeed_all},
    {"rmse_profile_hdir_deg_all", "deg", "direction RMSE vs profile (whole run)", 2,
     &WindMetrics::rmse_profile_hdir_deg_all},
    {"rmse_profile_vertical_all", "m/s", "vertical RMSE vs profile (whole run)", 3,
     &WindMetrics::rmse_profile_vertical_all},
    {"mean_alpha_deg", "deg", "mean alpha", 3, &WindMetrics::mean_alpha_deg},
    {"mean_CL", "", "mean C_L", 4, &WindMetrics::mean_CL},
    {"mean_CD", "", "mean C_D", 4, &WindMetrics::mean_CD},
    {"true_mean_alpha_deg", "deg", "true mean alpha", 3, &WindMetrics::true_mean_alpha_deg},
    {"true_mean_CL", "", "true mean C_L", 4, &WindMetrics::true_mean_CL},
    {"true_mean_CD", "", "true mean C_D", 4, &WindMetrics::true_mean_CD},
    {"bias_wn", "m/s", "north wind bias", 3, &WindMetrics::bias_wn},
    {"bias_we", "m/s", "east wind bias", 3, &WindMetrics::bias_we},
    {"bias_wd", "m/s", "down wind bias", 3, &WindMetrics::bias_wd},
    {"rmse_wind_vector", "m/s", "wind vector RMSE", 3, &WindMetrics::rmse_wind_vector},
    {"rmse_profile_wind_vector", "m/s", "wind vector RMSE vs profile", 3,
     &WindMetrics::rmse_profile_wind_vector},
    {"rmse_wind_vector_all", "m/s", "wind vector RMSE (whole run)", 3,
     &WindMetrics::rmse_wind_vector_all},
    {"rmse_profile_wind_vector_all", "m/s", "wind vector RMSE vs profile (whole run)", 3,
     &WindMetrics::rmse_profile_wind_vector_all},
    {"rmse_wn", "m/s", "north wind RMSE", 3, &WindMetrics::rmse_wn},
    {"rmse_we", "m/s", "east wind RMSE", 3, &WindMetrics::rmse_we},
    {"rmse_wd", "m/s", "down wind RMSE", 3, &WindMetrics::rmse_wd},
    {"nis_ratio_gnss", "", "GNSS NIS ratio", 3, &WindMetrics::nis_ratio_gnss},
    {"nis_ratio_airspeed", "", "airspeed NIS ratio", 3, &WindMetrics::nis_ratio_airspeed},
    {"nis_ratio_rates", "", "rates NIS ratio", 3, &WindMetrics::nis_ratio_rates},
    {"nis_ratio_attitude", "", "attitude NIS ratio", 3, &WindMetrics::nis_ratio_attitude},
    {"nis_ratio_accel", "", "accelerometer NIS ratio", 3, &WindMetrics::nis_ratio_accel},
    {"nis_inconsistent", "", "share flagged inconsistent", 2, &WindMetrics::nis_inconsistent},
    {"lift_error_alpha_share", "", "share of the CL0 error taken by alpha", 3,
     &WindMetrics::lift_error_alpha_share},
    {"offset_CL0", "", "CL0 offset estimate", 4, &WindMetrics::offset_CL0},
    {"offset_CL0_sigma", "", "CL0 offset final sigma", 4, &WindMetrics::offset_CL0_sigma},
    {"offset_CL0_sigma_ratio", "", "CL0 offset sigma / prior", 3,
     &WindMetrics::offset_CL0_sigma_ratio},
    {"offset_CL0_true", "", "CL0 true offset", 4, &WindMetrics::offset_CL0_true},
    {"offset_CD0", "", "CD0 offset estimate", 5, &WindMetrics::offset_CD0},
    {"offset_CD0_sigma", "", "CD0 offset final sigma", 5, &WindMetrics::offset_CD0_sigma},
    {"offset_CD0_sigma_ratio", "", "CD0 offset sigma / prior", 3,
     &WindMetrics::offset_CD0_sigma_ratio},
    {"offset_CD0_true", "", "CD0 true offset", 5, &WindMetrics::offset_CD0_true},
    {"offset_CLalpha", "1/rad", "CLalpha offset estimate", 3, &WindMetrics::offset_CLalpha},
    {"offset_CLalpha_sigma", "1/rad", "CLalpha offset final sigma", 3,
     &WindMetrics::offset_CLalpha_sigma},
    {"offset_CLalpha_sigma_ratio", "", "CLalpha offset sigma / prior", 3,
     &WindMetrics::offset_CLalpha_sigma_ratio},
    {"offset_CLalpha_true", "1/rad", "CLalpha true offset", 3, &WindMetrics::offset_CLalpha_true},
    {"offset_Cm0", "", "Cm0 offset estimate", 4, &WindMetrics::offset_Cm0},
    {"offset_Cm0_sigma", "", "Cm0 offset final sigma", 4, &WindMetrics::offset_Cm0_sigma},
    {"offset_Cm0_sigma_ratio", "", "Cm0 offset sigma / prior", 3,
     &WindMetrics::offset_Cm0_sigma_ratio},
    {"offset_Cm0_true", "", "Cm0 true offset", 4, &WindMetrics::offset_Cm0_true},
    {"offset_CYbeta", "1/rad", "CYbeta offset estimate", 3, &WindMetrics::offset_CYbeta},
    {"offset_CYbeta_sigma", "1/rad", "CYbeta offset final sigma", 3,
     &WindMetrics::offset_CYbeta_sigma},
    {"offset_CYbeta_sigma_ratio", "", "CYbeta offset sigma / prior", 3,
     &WindMetrics::offset_CYbeta_sigma_ratio},
    {"offset_CYbeta_true", "1/rad", "CYbeta true offset", 3, &WindMetrics::offset_CYbeta_true},
}};
inline constexpr std::size_t kNumMetrics = kMetrics.size();

// Position of a metric in kMetrics; nullopt for a name that is not a metric.
std::optional<std::size_t> MetricIndex(std::string_view name);
// The row of a metric; nullptr for a name that is not a metric.
const MetricInfo* FindMetric(std::string_view name);

}  // namespace aerosens
