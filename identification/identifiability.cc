#include "identification/identifiability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/aircraft/parameters.h"

namespace aerosens::identification {
namespace {

enum class Cat {
  kIntercept,         // CL0, CD0, Cm0
  kAlphaSlope,        // CLalpha, CDalpha, CDalpha2, Cmalpha
  kElevator,          // CLde, CDde, CDde2, Cmde
  kPitchRate,         // CLq, Cmq
  kLateralIntercept,  // CY0, Cl0, Cn0
  kBeta,              // CYbeta, Clbeta, Cnbeta, CDbeta, CDbeta2
  kAileron,           // CYda, Clda, Cnda
  kRollRate,          // CYp, Clp, Cnp
  kYawRate,           // CYr, Clr, Cnr
  kThrust,            // T_p
  kWindHorizontal,    // wind_n, wind_e
  kWindVertical,      // wind_d
  kAccelBias,         // accel_bias_*
  kAirspeedScale,     // airspeed_scale
  kOther,
};

Cat CategoryOf(const std::string& n) {
  static const std::vector<std::pair<std::set<std::string>, Cat>> table = {
      {{"CL0", "CD0", "Cm0"}, Cat::kIntercept},
      {{"CLalpha", "CDalpha", "CDalpha2", "Cmalpha"}, Cat::kAlphaSlope},
      {{"CLde", "CDde", "CDde2", "Cmde"}, Cat::kElevator},
      {{"CLq", "Cmq"}, Cat::kPitchRate},
      {{"CY0", "Cl0", "Cn0"}, Cat::kLateralIntercept},
      {{"CYbeta", "Clbeta", "Cnbeta", "CDbeta", "CDbeta2"}, Cat::kBeta},
      {{"CYda", "Clda", "Cnda"}, Cat::kAileron},
      {{"CYp", "Clp", "Cnp"}, Cat::kRollRate},
      {{"CYr", "Clr", "Cnr"}, Cat::kYawRate},
      {{"T_p"}, Cat::kThrust},
      {{"wind_n", "wind_e"}, Cat::kWindHorizontal},
      {{"wind_d"}, Cat::kWindVertical},
      {{"accel_bias_x", "accel_bias_y", "accel_bias_z"}, Cat::kAccelBias},
      {{"airspeed_scale"}, Cat::kAirspeedScale},
  };
  for (const auto& [names, cat] : table) {
    if (names.count(n) > 0) return cat;
  }
  return Cat::kOther;
}

bool IsLateral(Cat c) {
  return c == Cat::kLateralIntercept || c == Cat::kBeta || c == Cat::kAileron ||
         c == Cat::kRollRate || c == Cat::kYawRate;
}

// What moves the regressor of one category.
std::string Moves(Cat c) {
  switch (c) {
    case Cat::kIntercept:
      return "flight at several trim points";
    case Cat::kAlphaSlope:
      return "angle-of-attack variation (elevator doublets, 3-2-1-1 or multisine)";
    case Cat::kElevator:
      return "elevator inputs uncorrelated with alpha (3-2-1-1 or orthogonal multisine)";
    case Cat::kPitchRate:
      return "pitch-rate excitation (elevator doublets near the short-period frequency)";
    case Cat::kLateralIntercept:
      return "flight at several sideslip angles";
    case Cat::kBeta:
      return "sideslip variation (aileron doublets, turns)";
    case Cat::kAileron:
      return "aileron inputs (doublets or multisine)";
    case Cat::kRollRate:
      return "roll-rate excitation (aileron doublets)";
    case Cat::kYawRate:
      return "yaw-rate excitation (turns, aileron doublets)";
    case Cat::kThrust:
      return "throttle steps or a throttle multisine";
    case Cat::kWindHorizontal:
      return "heading changes (turns or orbits)";
    case Cat::kWindVertical:
      return "banked turns or orbits and airspeed changes";
    case Cat::kAccelBias:
      return "airspeed (dynamic-pressure) changes";
    case Cat::kAirspeedScale:
      return "heading changes (turns or orbits) and airspeed changes";
    case Cat::kOther:
      return "more excitation";
  }
  return "more excitation";
}

bool Pair(Cat a, Cat b, Cat x, Cat y) { return (a == x && b == y) || (a == y && b == x); }
bool PairAny(Cat a, Cat b, Cat x, std::initializer_list<Cat> ys) {
  for (Cat y : ys) {
    if (Pair(a, b, x, y)) return true;
  }
  return false;
}

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

}  // namespace

std::string IssueKindName(IssueKind kind) {
  switch (kind) {
    case IssueKind::kRankDeficient:
      return "rank deficiency";
    case IssueKind::kHighCorrelation:
      return "high correlation";
    case IssueKind::kLargeRelativeError:
      return "large relative error";
    case IssueKind::kNoExcitation:
      return "insufficient excitation";
  }
  return "issue";
}

std::string ExcitationAdvice(const std::string& name_a, const std::string& name_b) {
  const Cat a = CategoryOf(name_a), b = CategoryOf(name_b);
  if (name_b.empty() || name_a == name_b) return "needs " + Moves(a) + ", or a longer log";
  if (Pair(a, b, Cat::kIntercept, Cat::kAlphaSlope) ||
      Pair(a, b, Cat::kIntercept, Cat::kIntercept)) {
    return "vary the angle of attack with elevator doublets, 3-2-1-1 or multisine inputs and with "
           "airspeed changes: level flight at "
           "one airspeed holds alpha nearly constant, so an intercept and its alpha slope are not "
           "separable";
  }
  if (PairAny(
          a, b, Cat::kWindVertical,
          {Cat::kIntercept, Cat::kAlphaSlope, Cat::kElevator, Cat::kAccelBias, Cat::kPitchRate})) {
    return "level flight alone cannot separate the vertical wind from the angle of attack: fly "
           "banked turns or orbits (the vertical "
           "wind then also moves the sideslip) and vary the airspeed with the throttle (a "
           "wind-induced alpha scales with 1/V, a lift "
           "coefficient acts with V^2)";
  }
  if (PairAny(a, b, Cat::kWindHorizontal,
              {Cat::kAirspeedScale, Cat::kThrust, Cat::kIntercept, Cat::kAlphaSlope,
               Cat::kAccelBias})) {
    return "fly turns or orbits: heading changes separate the horizontal wind (fixed in NED) from "
           "airspeed and drag errors (fixed "
           "in body axes)";
  }
  if (PairAny(a, b, Cat::kWindHorizontal, {Cat::kWindHorizontal, Cat::kWindVertical})) {
    return "fly turns or orbits with pitch changes: wind components are told apart by changes of "
           "heading and attitude";
  }
  if (PairAny(a, b, Cat::kThrust,
              {Cat::kIntercept, Cat::kAlphaSlope, Cat::kElevator, Cat::kAirspeedScale})) {
    return "vary the throttle (steps or a multisine) at several airspeeds: at constant throttle "
           "thrust and drag trade off";
  }
  if (PairAny(a, b, Cat::kElevator,
              {Cat::kIntercept, Cat::kAlphaSlope, Cat::kPitchRate, Cat::kElevator})) {
    return "excite the elevator independently of alpha: 3-2-1-1 or orthogonal multisine inputs "
           "(the autopilot's elevator action "
           "follows alpha)";
  }
  if (PairAny(a, b, Cat::kPitchRate, {Cat::kIntercept, Cat::kAlphaSlope})) {
    return "excite pitch rate independently of alpha: elevator doublets near the short-period "
           "frequency";
  }
  if (IsLateral(a) && IsLateral(b)) {
    return "excite the lateral axis: aileron doublets or a multisine and turns, so that sideslip, "
           "roll rate and yaw rate vary "
           "independently";
  }
  if (a == Cat::kAccelBias || b == Cat::kAccelBias) {
    return "vary the airspeed (dynamic pressure): a constant accelerometer bias does not scale "
           "with qbar, aerodynamic terms do";
  }
  if (a == Cat::kAirspeedScale || b == Cat::kAirspeedScale) {
    return "fly turns or orbits and vary the airspeed: a scale error grows with airspeed, a wind "
           "error changes with heading";
  }
  return "excite " + Moves(a) + " independently of " + Moves(b);
}

std::vector<IdentifiabilityIssue> AnalyzeIdentifiability(
    std::vector<EstimatedQuantity>* quantities, const Eigen::MatrixXd& correlation,
    const std::vector<NullDirection>& null_directions, const IdentifiabilityOptions& options) {
  auto& q = *quantities;
  std::vector<IdentifiabilityIssue> issues;
  const auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };

  for (const NullDirection& dir : null_directions) {
    NullDirection sorted = dir;
    double total = 0.0;
    for (const auto& [n, s] : sorted) total += s;
    if (total <= 0.0) continue;
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& x, const auto& y) { return x.second > y.second; });
    IdentifiabilityIssue issue;
    issue.kind = IssueKind::kRankDeficient;
    std::string shares;
    for (const auto& [n, s] : sorted) {
      if (s / total < 0.05 && issue.parameters.size() >= 1) break;
      issue.parameters.push_back(n);
      shares += (shares.empty() ? "" : ", ") + n + " " + Fmt("%.2f", s / total);
    }
    std::string list;
    for (const auto& n : issue.parameters) list += (list.empty() ? "" : ", ") + n;
    issue.message = issue.parameters.size() > 1
                        ? "the data do not determine " + list +
                              " separately (null direction shares: " + shares + ")"
                        : "the data do not determine " + list + " at all";
    issue.advice = ExcitationAdvice(issue.parameters[0],
                                    issue.parameters.size() > 1 ? issue.parameters[1] : "");
    for (const auto& n : issue.parameters) {
      const int i = index_of(n);
      if (i >= 0) q[static_cast<std::size_t>(i)].identified = false;
    }
    issues.push_back(issue);
  }

  std::vector<IdentifiabilityIssue> corr;
  const Eigen::Index nq = static_cast<Eigen::Index>(q.size());
  for (Eigen::Index i = 0; i < nq; ++i) {
    for (Eigen::Index j = i + 1; j < nq; ++j) {
      const double rho = correlation(i, j);
      if (!(std::abs(rho) > options.correlation_threshold)) continue;
      IdentifiabilityIssue issue;
      issue.kind = IssueKind::kHighCorrelation;
      const auto& a = q[static_cast<std::size_t>(i)];
      const auto& b = q[static_cast<std::size_t>(j)];
      issue.parameters = {a.name, b.name};
      issue.value = rho;
      issue.message = a.name + " and " + b.name + " are correlated (rho = " + Fmt("%+.4f", rho) +
                      " > " + Fmt("%.2f", options.correlation_threshold) +
                      " in magnitude): only a combination of them is determined";
      issue.advice = ExcitationAdvice(a.name, b.name);
      q[static_cast<std::size_t>(i)].identified = false;
      q[static_cast<std::size_t>(j)].identified = false;
      corr.push_back(issue);
    }
  }
  std::sort(corr.begin(), corr.end(),
            [](const auto& x, const auto& y) { return std::abs(x.value) > std::abs(y.value); });
  issues.insert(issues.end(), corr.begin(), corr.end());

  for (Eigen::Index i = 0; i < nq; ++i) {
    auto& e = q[static_cast<std::size_t>(i)];
    const bool wind =
        CategoryOf(e.name) == Cat::kWindHorizontal || CategoryOf(e.name) == Cat::kWindVertical;
    const double rse = std::abs(e.estimate) > 0.0 ? e.std_error / std::abs(e.estimate)
                                                  : std::numeric_limits<double>::infinity();
    const bool bad = wind ? e.std_error > 0.5 : !(rse <= options.relative_error_threshold);
    if (!bad) continue;
    Eigen::Index partner = -1;
    double best = 0.0;
    for (Eigen::Index j = 0; j < nq; ++j) {
      if (j != i && std::abs(correlation(i, j)) > best) {
        best = std::abs(correlation(i, j));
        partner = j;
      }
    }
    IdentifiabilityIssue issue;
    issue.kind = IssueKind::kLargeRelativeError;
    issue.parameters = {e.name};
    std::string partner_text;
    if (partner >= 0) {
      issue.parameters.push_back(q[static_cast<std::size_t>(partner)].name);
      partner_text = "; most correlated with " + q[static_cast<std::size_t>(partner)].name +
                     " (rho = " + Fmt("%+.3f", correlation(i, partner)) + ")";
    }
    if (wind) {
      issue.value = e.std_error;
      issue.message =
          e.name + ": standard error " + Fmt("%.3g", e.std_error) + " m/s > 0.5 m/s" + partner_text;
    } else {
      issue.value = rse;
      issue.message =
          e.name + ": relative standard error " +
          (std::isfinite(rse) ? Fmt("%.0f", 100.0 * rse) + "%" : std::string("infinite")) + " > " +
          Fmt("%.0f", 100.0 * options.relative_error_threshold) + "%" + partner_text;
    }
    issue.advice = ExcitationAdvice(
        e.name, partner >= 0 && best > 0.5 ? q[static_cast<std::size_t>(partner)].name : "");
    e.identified = false;
    issues.push_back(issue);
  }
  return issues;
}

namespace {

// The names of the quantities a fit with these options estimates (EstimatedQuantity::name).
std::vector<std::string> EstimatedNames(const FitOptions& o) {
  std::vector<std::string> names;
  for (int p : o.free_params) names.emplace_back(kParamNames[static_cast<std::size_t>(p)]);
  const char* axes[] = {"accel_bias_x", "accel_bias_y", "accel_bias_z"};
  for (std::size_t a = 0; a < 3; ++a) {
    if (o.biases.accel_axes[a]) names.emplace_back(axes[a]);
  }
  if (o.biases.airspeed_scale) names.emplace_back("airspeed_scale");
  if (o.wind.model != WindModel::kFixed) {
    for (const char* w : {"wind_n", "wind_e", "wind_d"}) names.emplace_back(w);
  }
  return names;
}

std::string Join(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace

std::string ExcitationGap::Message() const {
  return why + ": " + effect + " (" + Join(quantities) + ") " +
         (quantities.size() > 1 ? "are not separated by the data"
                                : "is not determined by the data") +
         "; " + remedy;
}

std::vector<ExcitationGap> FindExcitationGaps(const ExcitationSummary& e, const FitOptions& o,
                                              bool vanes_used) {
  const std::vector<std::string> estimated = EstimatedNames(o);
  const auto has = [&](const std::string& n) {
    return std::find(estimated.begin(), estimated.end(), n) != estimated.end();
  };
  std::vector<ExcitationGap> gaps;
  // Adds the gap with those of `names` that are estimated (each once), if any.
  const auto add = [&](std::string why, std::string effect, const std::vector<std::string>& names,
                       std::string remedy) {
    ExcitationGap g{std::move(why), std::move(effect), {}, std::move(remedy)};
    for (const auto& n : names) {
      if (has(n) && std::find(g.quantities.begin(), g.quantities.end(), n) == g.quantities.end())
        g.quantities.push_back(n);
    }
    if (!g.quantities.empty()) gaps.push_back(std::move(g));
  };
  if (!e.pitch_excited()) {
    // An intercept alone is determined in level flight; with its slope it is not. Elevator and
    // pitch-rate derivatives need their regressor moved.
    std::vector<std::string> names;
    for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
             {"CL0", "CLalpha"}, {"CD0", "CDalpha"}, {"Cm0", "Cmalpha"}, {"CDalpha", "CDalpha2"}}) {
      if (has(a) && has(b)) {
        names.push_back(a);
        names.push_back(b);
      }
    }
    for (const char* n : {"CLde", "CDde", "CDde2", "Cmde", "CLq", "Cmq"}) names.emplace_back(n);
    add("no pitch excitation (elevator std " + Fmt("%.2f", e.elevator_std_deg) +
            " deg, pitch-rate std " + Fmt("%.2f", e.pitch_rate_std_deg_s) + " deg/s)",
        "level flight holds alpha, the elevator and the pitch rate nearly constant, so intercepts, "
        "slopes and control derivatives",
        names, "add elevator doublets, 3-2-1-1 or multisine inputs");
  }
  if (!e.roll_excited()) {
    add("no roll excitation (aileron std " + Fmt("%.2f", e.aileron_std_deg) +
            " deg, roll-rate std " + Fmt("%.2f", e.roll_rate_std_deg_s) + " deg/s)",
        "sideslip, roll, yaw-rate and aileron derivatives",
        {"CYbeta", "Clbeta", "Cnbeta", "CYp", "Clp", "Cnp", "CYr", "Clr", "Cnr", "CYda", "Clda",
         "Cnda", "CDbeta", "CDbeta2"},
        "add aileron doublets and turns");
  }
  if (!e.throttle_excited() && has("T_p") && (has("CD0") || has("CDalpha"))) {
    add("no throttle excitation (throttle std " + Fmt("%.3f", e.throttle_std) + ")",
        "thrust and drag trade off at constant throttle, so", {"T_p", "CD0", "CDalpha"},
        "add throttle steps or a multisine");
  }
  if (o.wind.model != WindModel::kFixed && !e.heading_changed()) {
    add("no heading change (heading spans " + Fmt("%.1f", e.heading_span_deg) + " deg)",
        "on one heading an airspeed calibration error looks like a steady horizontal wind, so the "
        "horizontal wind components",
        {"wind_n", "wind_e", "airspeed_scale"}, "add turns or orbits");
  }
  if (o.wind.model != WindModel::kFixed && !e.banked() && !vanes_used &&
      (has("CL0") || has("CLalpha") || has("CLde"))) {
    add("no banked flight (|bank| <= " + Fmt("%.1f", e.max_bank_deg) + " deg) and no vanes",
        "in wings-level flight a steady vertical wind shifts the angle of attack like a lift "
        "error, so the vertical wind and the lift coefficients",
        {"wind_d", "CL0", "CLalpha", "CLde"}, "add turns or orbits, or fly with vanes");
  }
  return gaps;
}

std::vector<IdentifiabilityIssue> ExcitationIssues(const FitData& data, const FitOptions& options,
                                                   std::vector<EstimatedQuantity>* quantities) {
  std::vector<IdentifiabilityIssue> issues;
  if (data.samples.size() < 2) return issues;
  for (const ExcitationGap& g :
       FindExcitationGaps(SummarizeExcitation(data), options, data.has_vanes)) {
    IdentifiabilityIssue issue;
    issue.kind = IssueKind::kNoExcitation;
    issue.parameters = g.quantities;
    issue.message = g.Message();
    issue.advice =
        ExcitationAdvice(g.quantities[0], g.quantities.size() > 1 ? g.quantities[1] : "");
    for (auto& q : *quantities) {
      if (std::find(g.quantities.begin(), g.quantities.end(), q.name) != g.quantities.end())
        q.identified = false;
    }
    issues.push_back(std::move(issue));
  }
  return issues;
}

}  // namespace aerosens::identification
