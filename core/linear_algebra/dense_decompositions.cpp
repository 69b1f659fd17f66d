// SPDX-License-Identifier: GPL-3.0-or-later
#include "linear_algebra/dense_decompositions.hpp"

template class Eigen::JacobiSVD<Eigen::MatrixXd>;
template class Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;
template class Eigen::HouseholderQR<Eigen::MatrixXd>;
template class Eigen::LDLT<Eigen::MatrixXd>;
