#pragma once
// Eigen aliases used across koopctl. Fixed-size types for the 2-DoF inner loop (no allocation per
// step), dynamic ones for data (snapshot matrices, lifted states).

#include <Eigen/Core>

namespace koopctl {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Vec4 = Eigen::Vector4d;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;

}  // namespace koopctl
