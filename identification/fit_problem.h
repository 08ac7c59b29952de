// The Ceres problem of one aerodynamic fit (or of a validation wind re-fit): the residual blocks
// of identification/residuals.h (one per sample, Ceres autodiff), the wind-smoothness prior between
// piecewise-linear knots, the parameter blocks with their bounds, and the storage they point at.
// FitAerodynamicModel (fit.h) builds one, solves it and reads the covariance from it; the
// identification benchmark evaluates its cost and Jacobian.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/aircraft/parameters.h"
#include "core/math/types.h"
#include "identification/fit.h"
#include "identification/fit_data.h"
#include "identification/fit_options.h"
#include "identification/residuals.h"

namespace aerosens::identification {

// The unknowns a fit has under `options` (free coefficients, wind knots per sample, bias axes,
// airspeed scale).
ResidualLayout MakeLayout(const FitOptions& options);

class FitProblem {
 public:
  // Starts from the prior (clamped into the bounds, with a warning) and an initial wind from the
  // wind triangle; wind knots without samples nearby are dropped (with a warning).
  FitProblem(const FitData& data, const Aircraft& prior, const FitOptions& options,
             const ChannelSet& channels, const ResidualLayout& layout,
             std::vector<std::string>* warnings);
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  const WindKnots& wind() const { return wind_; }
  const ResidualLayout& layout() const { return layout_; }
  ceres::Problem& problem() { return *problem_; }
  // Parameter blocks in the unknowns' column order (ResidualLayout::FirstWindColumn and the rest).
  const std::vector<double*>& blocks() const { return blocks_; }
  const std::vector<int>& block_sizes() const { return block_sizes_; }
  int num_unknowns() const {
    int n = 0;
    for (int s : block_sizes_) n += s;
    return n;
  }
  const std::vector<ceres::ResidualBlockId>& sample_blocks() const { return sample_blocks_; }
  const std::vector<ceres::ResidualBlockId>& all_blocks() const { return all_residual_blocks_; }

  // Levenberg-Marquardt; progress lines (iteration, cost) to `progress` when not null and
  // options.solver.progress. Copies the solution into wind(), accel_bias(), coeffs().
  ceres::Solver::Summary Solve(std::ostream* progress, const std::string& label);

  // The prior with the estimated coefficients.
  Aircraft Fitted() const;
  const std::vector<double>& coeffs() const { return coeffs_; }
  Vec3d accel_bias() const { return bias_; }
  double airspeed_scale() const { return scale_; }

 private:
  void DropUnsupportedKnots(std::vector<std::string>* warnings);
  // Wind from the wind triangle with the airspeed measurement and the prior's angle of attack at
  // the measured normal specific force, averaged per knot with the interpolation weights.
  void InitialWind();
  void Build();

  const FitData& data_;
  const Aircraft& prior_;
  const FitOptions& options_;
  const ChannelSet& channels_;
  ResidualLayout layout_;
  MassProperties mp_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<double> coeffs_;
  std::array<double, 3> bias_storage_{};
  Vec3d bias_ = Vec3d::Zero();
  double scale_ = 1.0;
  WindKnots wind_;
  std::vector<double> wind_storage_;
  std::vector<double*> blocks_;
  std::vector<int> block_sizes_;
  std::vector<ceres::ResidualBlockId> sample_blocks_;
  std::vector<ceres::ResidualBlockId> all_residual_blocks_;
};

}  // namespace aerosens::identification
