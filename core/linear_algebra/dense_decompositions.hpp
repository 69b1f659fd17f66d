// SPDX-License-Identifier: GPL-3.0-or-later
// The dynamic-size decompositions the offline fits use (self-calibration, identification),
// compiled once in dense_decompositions.cpp: each instantiation of Eigen's SVD or pivoted QR costs
// 3–6 s of compile in every file that uses it, and the build runs on two cores.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

extern template class Eigen::JacobiSVD<Eigen::MatrixXd>;
extern template class Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;
extern template class Eigen::HouseholderQR<Eigen::MatrixXd>;
extern template class Eigen::LDLT<Eigen::MatrixXd>;
