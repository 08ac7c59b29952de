// Short aliases for the fixed-size Eigen types used throughout aerosens.
#pragma once

#include <Eigen/Dense>

namespace aerosens {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Quat = Eigen::Quaternion<T>;

using Vec3d = Vec3<double>;
using Mat3d = Mat3<double>;
using Quatd = Quat<double>;

inline constexpr double kGravity = 9.80665;  // m/s^2, standard gravity (docs/method.md §1)
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace aerosens
