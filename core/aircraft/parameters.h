// The named parameters of the aircraft model: the aerodynamic coefficients of docs/method.md §2 (and the
// X8 quadratic drag terms of Gryte et al. 2018) plus the thrust figure T_p. Every parameter is
// addressable by its name, so that sweeps and identification can set any of them.
//
// ModelParameters<T> is templated on the scalar so that Ceres jets can flow through the model when
// identification fits coefficients; the simulator and the EKF use ModelParameters<double>.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aerosens {

// Index of each model parameter. Rates are nondimensional (p_hat = p b / 2V, q_hat = q cbar / 2V,
// r_hat = r b / 2V); angles and deflections in radians; coefficients per radian.
// clang-format off: one line per coefficient group
enum Param : int {
  // Lift: C_L = CL0 + CLalpha alpha + CLq q_hat + CLde delta_e
  kCL0,
  kCLalpha,
  kCLq,
  kCLde,
  // Drag: C_D = CD0 + CDalpha alpha + CDalpha2 alpha^2 + CDde delta_e
  //             [+ CDbeta beta + CDbeta2 beta^2 + CDde2 delta_e^2 in the quadratic form]
  kCD0,
  kCDalpha,
  kCDalpha2,
  kCDde,
  kCDbeta,
  kCDbeta2,
  kCDde2,
  // Side force: C_C = CY0 + CYbeta beta + CYp p_hat + CYr r_hat + CYda delta_a
  kCY0,
  kCYbeta,
  kCYp,
  kCYr,
  kCYda,
  // Roll: C_l = Cl0 + Clbeta beta + Clp p_hat + Clr r_hat + Clda delta_a
  kCl0,
  kClbeta,
  kClp,
  kClr,
  kClda,
  // Pitch: C_m = Cm0 + Cmalpha alpha + Cmq q_hat + Cmde delta_e
  kCm0,
  kCmalpha,
  kCmq,
  kCmde,
  // Yaw: C_n = Cn0 + Cnbeta beta + Cnp p_hat + Cnr r_hat + Cnda delta_a
  kCn0,
  kCnbeta,
  kCnp,
  kCnr,
  kCnda,
  // Thrust: maximum thrust T_p in N of the linear model T = T_p delta_p.
  kTp,
  kNumParams
};
// clang-format on

inline constexpr int kNumAeroCoefficients = kTp;  // all parameters before kTp are aerodynamic

inline constexpr std::array<std::string_view, kNumParams> kParamNames = {
    "CL0",    "CLalpha", "CLq",    "CLde", "CD0",    "CDalpha", "CDalpha2", "CDde",
    "CDbeta", "CDbeta2", "CDde2",  "CY0",  "CYbeta", "CYp",     "CYr",      "CYda",
    "Cl0",    "Clbeta",  "Clp",    "Clr",  "Clda",   "Cm0",     "Cmalpha",  "Cmq",
    "Cmde",   "Cn0",     "Cnbeta", "Cnp",  "Cnr",    "Cnda",    "T_p"};

// Unit of each parameter, beside its name: per radian for a derivative with respect to an angle or
// a deflection, per radian squared for the quadratic terms, "" for the dimensionless ones (the
// constant terms and the derivatives with respect to the nondimensional rates), N for T_p.
// clang-format off
inline constexpr std::array<std::string_view, kNumParams> kParamUnits = {
    "", "1/rad", "", "1/rad",
    "", "1/rad", "1/rad^2", "1/rad", "1/rad", "1/rad^2", "1/rad^2",
    "", "1/rad", "", "", "1/rad",
    "", "1/rad", "", "", "1/rad",
    "", "1/rad", "", "1/rad",
    "", "1/rad", "", "", "1/rad",
    "N"};
// clang-format on

// The two forms of the aerodynamic model (Gryte et al. 2018): `linear` is docs/method.md §2 (with the optional
// CDalpha2 term); `quadratic` adds CDbeta, CDbeta2 and CDde2 as in the Skywalker X8 code.
enum class ModelForm { kLinear, kQuadratic };

// True if the parameter enters the model in this form (the linear form ignores CDbeta, CDbeta2, CDde2).
constexpr bool ParamUsedInForm(int index, ModelForm form) {
  if (form == ModelForm::kQuadratic) return true;
  return index != kCDbeta && index != kCDbeta2 && index != kCDde2;
}

// Parameter index from its name; nullopt if unknown.
std::optional<int> ParamFromName(std::string_view name);
// Throws InputError("unknown coefficient 'X'; valid names: ...") if unknown. `context` prefixes the message.
int ParamFromNameOrThrow(std::string_view name, const std::string& context);
// Comma-separated list of all parameter names, for error messages.
std::string ParamNameList();
// The names of the aerodynamic coefficients used by a form (27 in linear, 30 in quadratic).
std::vector<std::string> AeroCoefficientNames(ModelForm form);

template <typename T>
struct ModelParameters {
  std::array<T, kNumParams> v{};

  T& operator[](int i) { return v[static_cast<std::size_t>(i)]; }
  const T& operator[](int i) const { return v[static_cast<std::size_t>(i)]; }

  template <typename U>
  ModelParameters<U> Cast() const {
    ModelParameters<U> out;
    for (int i = 0; i < kNumParams; ++i) out[i] = U(v[static_cast<std::size_t>(i)]);
    return out;
  }
};

}  // namespace aerosens
