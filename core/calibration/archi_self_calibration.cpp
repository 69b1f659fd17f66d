// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/archi_self_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "linear_algebra/dense_decompositions.hpp"

#include "robots/archi/archi_forward_kinematics.hpp"
#include "robots/archi/archi_kinematics.hpp"

namespace nacelle::calibration {
namespace {

using archi::ArchiModel;
using archi::DriveJacobian;
using archi::kDriveCount;

// Why the closure sees what it sees. A pair's sum and difference give its joint point's x and
// its arm's run s: x12 = (m1 + m2 − o1 − o2)/2, s1 = (m2 − m1 − (o2 − o1))/2, and likewise for
// pair 34. The one equation left is the nacelle's width, |B34 − B12| = 2d:
//   (x34 − x12)² + (√(L² − s2²) − √(L² − s1²))² = 4d².
// The common offset drops out of every term (unobservable). What is left is three offset
// combinations (the pairs' relative shift, each pair's spread) and L, d, seen as functions of
// (y, θ) only: the rows of the reduced Jacobian, divided by 4d, are
//   [−cos θ, −sin θ s1/h1, sin θ s2/h2, L sin θ (1/h2 − 1/h1), −2]   (h = √(L² − s²))
// over (shift, spread12, spread34, L, d): the shift and d part only where cos θ varies, the
// spreads and L only where sin θ ≠ 0 and the arm heights h vary.

/// ∂q/∂L and ∂q/∂d (m/m, 4) at a reachable pose; see archi_kinematics.hpp for q.
void geometryDerivatives(const ArchiModel& model, const Pose& pose, DriveVector& dq_dl,
                         DriveVector& dq_dd) {
  const double l = model.arm_length, d = model.nacelle_half_width;
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const double y12 = pose.y() - d * s, y34 = pose.y() + d * s;
  const double s1 = std::sqrt(l * l - y12 * y12), s2 = std::sqrt(l * l - y34 * y34);
  dq_dl << -l / s1, l / s1, -l / s2, l / s2;
  // x12 = x − d cos θ, y12 = y − d sin θ (and + for pair 34): ∂s1/∂d = y12 sin θ / s1.
  const double ds1 = y12 * s / s1, ds2 = -y34 * s / s2;
  dq_dd << -c - ds1, -c + ds1, c - ds2, c + ds2;
}

/// Unit left null vector of J_m (4×3): the one direction of drive space no pose change reaches.
DriveVector loopNormal(const DriveJacobian& jm) {
  const Eigen::HouseholderQR<DriveJacobian> qr(jm);
  const Eigen::Matrix4d q = qr.householderQ();
  return q.col(3);
}

struct Parameters {
  DriveVector offsets = DriveVector::Zero();
  double arm_length = 0.0;
  double half_width = 0.0;
};

/// The closure at every reading for given parameters: residuals e (m, N), the reduced Jacobian
/// (N × P) and the poses (warm starts for the next evaluation).
struct Closure {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
  std::vector<Pose> poses;
  int failed_reading = -1;  ///< a reading no pose explains, -1 if none

  double cost() const { return residual.squaredNorm(); }
};

/// A start for a reading's pose from its two pairs alone: each pair fixes its joint point
/// (midpoint of its carriages, arm's height from the half span), C between them, θ along them.
/// Their distance is 2d only for consistent readings, so this is a start, not the pose. The
/// three-drive poses the forward kinematics starts from can fail to exist with millimetres of
/// offset (at θ ≈ 0 with flat arms the lone carriage sits near L − 2d from the other joint
/// point); this never does while each pair is shorter than two arms.
std::optional<Pose> pairsGuess(const ArchiModel& model, const DriveVector& q) {
  const double l = model.arm_length;
  Eigen::Vector2d joint[2];
  for (int pair = 0; pair < 2; ++pair) {
    const double half_span = 0.5 * (q[2 * pair + 1] - q[2 * pair]);
    if (!(half_span > 0.0) || half_span >= l) return std::nullopt;
    joint[pair] << 0.5 * (q[2 * pair] + q[2 * pair + 1]),
        model.working_side * std::sqrt(l * l - half_span * half_span);
  }
  const Eigen::Vector2d c = 0.5 * (joint[0] + joint[1]);
  const Eigen::Vector2d axis = joint[1] - joint[0];
  return Pose(c.x(), c.y(), std::atan2(axis.y(), axis.x()));
}

class ClosureEvaluator {
 public:
  ClosureEvaluator(const ArchiModel& nominal, const std::vector<DriveVector>& readings,
                   const ArchiCalibrationOptions& options)
      : nominal_(nominal), readings_(readings), options_(options) {
    parameter_count_ =
        4 + (options.estimate_arm_length ? 1 : 0) + (options.estimate_half_width ? 1 : 0);
  }

  int parameterCount() const { return parameter_count_; }

  /// False (and closure.failed_reading set) when a reading has no pose under `p`.
  bool evaluate(const Parameters& p, const std::vector<Pose>* guesses, Closure& closure) const {
    ArchiModel model = nominal_;
    model.arm_length = p.arm_length;
    model.nacelle_half_width = p.half_width;
    const archi::ArchiKinematics kinematics(model);
    // Gauss–Newton converges only linearly on millimetres of closure residual (31 steps at a
    // flat-armed pose with 6 mm, against the control loop's 20): offline, allow many.
    archi::ForwardOptions fk_options;
    fk_options.max_iterations = 500;
    const archi::ArchiForwardKinematics forward(model, fk_options);
    const int n = static_cast<int>(readings_.size());
    closure.residual.resize(n);
    closure.jacobian.resize(n, parameter_count_);
    closure.poses.resize(readings_.size());
    closure.failed_reading = -1;
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const DriveVector corrected = readings_[k] - p.offsets;
      const std::optional<Pose> guess = guesses ? (*guesses)[k] : pairsGuess(model, corrected);
      if (!guess) {
        closure.failed_reading = i;
        return false;
      }
      const archi::ForwardSolution fk = forward.leastSquares(corrected, guess);
      DriveVector predicted;
      DriveJacobian jm;
      if (fk.status != archi::ForwardStatus::kConverged ||
          !kinematics.inverse(fk.pose, predicted, jm)) {
        closure.failed_reading = i;
        return false;
      }
      closure.poses[k] = fk.pose;
      const DriveVector normal = loopNormal(jm);
      closure.residual(i) = normal.dot(corrected - predicted);
      DriveVector dq_dl, dq_dd;
      geometryDerivatives(model, fk.pose, dq_dl, dq_dd);
      closure.jacobian.block<1, 4>(i, 0) = -normal.transpose();
      int column = 4;
      if (options_.estimate_arm_length) closure.jacobian(i, column++) = -normal.dot(dq_dl);
      if (options_.estimate_half_width) closure.jacobian(i, column++) = -normal.dot(dq_dd);
    }
    return true;
  }

  /// Gauged parameters (P − 1) → full (P): offsets through the zero-mean basis.
  Eigen::MatrixXd gaugeMap() const {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(parameter_count_, parameter_count_ - 1);
    t.topLeftCorner<4, 3>() = zeroMeanOffsetBasis();
    if (parameter_count_ > 4)
      t.bottomRightCorner(parameter_count_ - 4, parameter_count_ - 4).setIdentity();
    return t;
  }

  Parameters apply(const Parameters& p, const Eigen::VectorXd& full_step) const {
    Parameters out = p;
    out.offsets += full_step.head<4>();
    int column = 4;
    if (options_.estimate_arm_length) out.arm_length += full_step(column++);
    if (options_.estimate_half_width) out.half_width += full_step(column++);
    return out;
  }

 private:
  const ArchiModel& nominal_;
  const std::vector<DriveVector>& readings_;
  const ArchiCalibrationOptions& options_;
  int parameter_count_ = 4;
};

double rms(const Eigen::VectorXd& residual) {
  const double n = static_cast<double>(residual.size());
  return n > 0 ? std::sqrt(residual.squaredNorm() / n) : 0.0;
}

std::vector<double> toVector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

/// Fills the observability part of `result` from the reduced Jacobian; false when some
/// combination beyond the common offset is unobservable.
bool observe(const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& gauge_map,
             const ArchiCalibrationOptions& options, ArchiCalibrationResult& result) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> full(jacobian, Eigen::ComputeThinV);
  result.singular_values = full.singularValues();
  result.singular_vectors = full.matrixV();

  // The common offset, exactly: its column combination vanishes at every pose.
  const int p = static_cast<int>(jacobian.cols());
  Eigen::VectorXd common = Eigen::VectorXd::Zero(p);
  common.head<4>().setConstant(0.5);
  result.unobservable.clear();
  result.unobservable.push_back({toVector(common), (jacobian * common).norm(), true});

  // Everything else, in the gauge: what the readings could see.
  const Eigen::JacobiSVD<Eigen::MatrixXd> gauged(jacobian * gauge_map, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = gauged.singularValues();
  const double largest = sv.size() ? sv(0) : 0.0;
  result.observable_rank = 0;
  for (int k = 0; k < sv.size(); ++k) {
    if (largest > 0.0 && sv(k) > options.min_singular_ratio * largest) {
      ++result.observable_rank;
      continue;
    }
    const Eigen::VectorXd direction = gauge_map * gauged.matrixV().col(k);
    result.unobservable.push_back({toVector(direction), sv(k), false});
  }
  const double smallest = sv.size() ? sv(sv.size() - 1) : 0.0;
  result.condition_number = smallest > 0.0 ? largest / smallest : INFINITY;
  return result.observable_rank == p - 1;
}

std::string formatted(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

}  // namespace

/// The unobservable combinations beyond the gauge, "; "-separated.
static std::string unobservableText(const ArchiCalibrationResult& result) {
  std::string what;
  for (const UnobservableDirection& u : result.unobservable) {
    if (u.gauge) continue;
    if (!what.empty()) what += "; ";
    what += describeDirection(u.weights, result.parameter_names);
  }
  return what;
}

Eigen::Matrix<double, 4, 3> zeroMeanOffsetBasis() {
  Eigen::Matrix<double, 4, 3> b;
  b.col(0) << 1, -1, 0, 0;
  b.col(1) << 1, 1, -2, 0;
  b.col(2) << 1, 1, 1, -3;
  b.colwise().normalize();
  return b;
}

Eigen::Matrix<double, 1, 6> loopClosureRow(const ArchiModel& model, const Pose& pose) {
  Eigen::Matrix<double, 1, 6> row = Eigen::Matrix<double, 1, 6>::Zero();
  const archi::ArchiKinematics kinematics(model);
  DriveVector q;
  DriveJacobian jm;
  if (!kinematics.inverse(pose, q, jm)) return row;
  const DriveVector normal = loopNormal(jm);
  DriveVector dq_dl, dq_dd;
  geometryDerivatives(model, pose, dq_dl, dq_dd);
  row.head<4>() = -normal.transpose();
  row(4) = -normal.dot(dq_dl);
  row(5) = -normal.dot(dq_dd);
  return row;
}

namespace {

/// Refuses options and readings nothing can be calibrated from: status and reason in `result`.
bool refuseInput(const std::vector<DriveVector>& readings, const ArchiCalibrationOptions& options,
                 int observable, ArchiCalibrationResult& result) {
  const int n = static_cast<int>(readings.size());
  if (options.gauge == OffsetGauge::kRelativeToDrive &&
      (options.reference_drive < 0 || options.reference_drive >= kDriveCount)) {
    result.status = CalibrationStatus::kInvalidOptions;
    result.reason = formatted("reference drive %.0f: expected 1 to 4", options.reference_drive + 1);
    return true;
  }
  for (int i = 0; i < n; ++i) {
    if (!readings[static_cast<std::size_t>(i)].allFinite()) {
      result.status = CalibrationStatus::kNotFinite;
      result.reading = i;
      result.reason = formatted("reading %.0f holds a value that is not a finite number", i + 1);
      return true;
    }
  }
  if (n < observable + 1) {
    result.status = CalibrationStatus::kTooFewReadings;
    result.reason = formatted(
        "%.0f readings for %.0f observable parameters: at least one more reading than "
        "parameters is needed (and a noise estimate wants many more)",
        n, observable);
    return true;
  }
  return false;
}

/// Levenberg–Marquardt in the gauge (Marquardt's diagonal scaling) from `params`, whose closure
/// is `closure`; both left at the estimate. The gradient Jᵀe is exact for the eliminated
/// problem: each pose is optimal for its reading, so its derivative drops out (the envelope
/// theorem). Returns whether it converged; `iterations` counts the steps.
bool descend(const ClosureEvaluator& evaluator, const Eigen::MatrixXd& gauge_map,
             const ArchiCalibrationOptions& options, Parameters& params, Closure& closure,
             int& iterations) {
  double lambda = 1e-3;
  bool converged = false;
  iterations = 0;
  for (; iterations < options.max_iterations && !converged; ++iterations) {
    const Eigen::MatrixXd jg = closure.jacobian * gauge_map;
    const Eigen::MatrixXd normal = jg.transpose() * jg;
    const Eigen::VectorXd gradient = jg.transpose() * closure.residual;
    for (;;) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal();
      const Eigen::VectorXd step = gauge_map * damped.ldlt().solve(-gradient);
      const bool tiny = step.lpNorm<Eigen::Infinity>() < options.step_tolerance;
      const Parameters trial = evaluator.apply(params, step);
      Closure next;
      if (evaluator.evaluate(trial, &closure.poses, next) && next.cost() <= closure.cost()) {
        params = trial;
        closure = std::move(next);
        lambda = std::max(lambda / 10.0, 1e-12);
        converged = tiny;
        break;
      }
      lambda *= 10.0;
      // No smaller cost along ever shorter steps: the minimum, to rounding.
      if (tiny || lambda > 1e12) {
        converged = true;
        break;
      }
    }
  }
  return converged;
}

/// The estimate in the options' gauge and its standard deviations, into `result`: the
/// covariance in the zero-mean gauge, σ² from the residual (σ² (J_gᵀ J_g)⁻¹), mapped back.
void estimateWithUncertainty(const Parameters& params, const Closure& closure,
                             const Eigen::MatrixXd& gauge_map, int observable,
                             const ArchiCalibrationOptions& options,
                             ArchiCalibrationResult& result) {
  const int p = static_cast<int>(gauge_map.rows());
  const Eigen::MatrixXd jg = closure.jacobian * gauge_map;
  // One closure residual per reading.
  const double dof = static_cast<double>(closure.residual.size() - observable);
  const double variance = closure.residual.squaredNorm() / dof;
  const Eigen::MatrixXd gauged_cov =
      variance * (jg.transpose() * jg).ldlt().solve(Eigen::MatrixXd::Identity(p - 1, p - 1));
  Eigen::MatrixXd cov = gauge_map * gauged_cov * gauge_map.transpose();
  Eigen::VectorXd estimate = Eigen::VectorXd::Zero(p);
  estimate.head<4>() = params.offsets;
  if (options.gauge == OffsetGauge::kZeroMean) {
    // The start may have had a mean; the steps never change it (they are orthogonal to it).
    estimate.head<4>().array() -= params.offsets.mean();
  } else {
    // o − o_ref·1: a linear map A, covariance A C Aᵀ.
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(p, p);
    a.block<4, 1>(0, options.reference_drive).array() -= 1.0;
    estimate = a * estimate;
    cov = a * cov * a.transpose();
  }
  result.offsets = estimate.head<4>();
  result.offset_sigma = cov.diagonal().head<4>().cwiseMax(0.0).cwiseSqrt();
  int column = 4;
  if (options.estimate_arm_length) {
    result.arm_length = params.arm_length;
    result.arm_length_sigma = std::sqrt(std::max(0.0, cov(column, column)));
    ++column;
  }
  if (options.estimate_half_width) {
    result.half_width = params.half_width;
    result.half_width_sigma = std::sqrt(std::max(0.0, cov(column, column)));
  }
}

}  // namespace

ArchiCalibrationResult calibrateArchi(const ArchiModel& model,
                                      const std::vector<DriveVector>& readings,
                                      const ArchiCalibrationOptions& options) {
  ArchiCalibrationResult result;
  result.arm_length = model.arm_length;
  result.half_width = model.nacelle_half_width;
  result.gauge = options.gauge;
  result.reference_drive =
      options.gauge == OffsetGauge::kRelativeToDrive ? options.reference_drive : -1;
  result.parameter_names = {"o1", "o2", "o3", "o4"};
  if (options.estimate_arm_length) result.parameter_names.emplace_back("L");
  if (options.estimate_half_width) result.parameter_names.emplace_back("d");
  const ClosureEvaluator evaluator(model, readings, options);
  const int observable = evaluator.parameterCount() - 1;  // at best: the common offset never is
  if (refuseInput(readings, options, observable, result)) return result;

  Parameters params;
  params.offsets = options.initial_offsets;
  params.arm_length = model.arm_length;
  params.half_width = model.nacelle_half_width;
  Closure closure;
  if (!evaluator.evaluate(params, nullptr, closure)) {
    result.status = CalibrationStatus::kUnreachable;
    result.reading = closure.failed_reading;
    result.reason = formatted(
        "reading %.0f: no pose of the nominal geometry reaches these drive positions "
        "(a pair too far apart or crossed, or the wrong side of the rails)",
        closure.failed_reading + 1);
    return result;
  }
  result.rms_before = rms(closure.residual);

  const Eigen::MatrixXd gauge_map = evaluator.gaugeMap();
  if (!observe(closure.jacobian, gauge_map, options, result)) {
    result.status = CalibrationStatus::kUnobservable;
    result.reason =
        "the readings cannot tell these combinations apart (spread the poses in y "
        "and θ; x along the rail tells nothing): " +
        unobservableText(result);
    return result;
  }
  const bool converged = descend(evaluator, gauge_map, options, params, closure, result.iterations);
  result.rms_after = rms(closure.residual);
  // Seen at the start need not mean seen at the estimate (the rows move with the poses).
  const bool observable_at_estimate = observe(closure.jacobian, gauge_map, options, result);
  estimateWithUncertainty(params, closure, gauge_map, observable, options, result);
  if (!observable_at_estimate) {
    result.status = CalibrationStatus::kUnobservable;
    result.reason = "at the estimate the readings cannot tell these combinations apart: " +
                    unobservableText(result);
    return result;
  }
  if (!converged) {
    result.status = CalibrationStatus::kNotConverged;
    result.reason = formatted("no convergence in %.0f iterations", options.max_iterations);
    return result;
  }
  result.status = CalibrationStatus::kSolved;
  return result;
}

std::string describeDirection(const std::vector<double>& weights,
                              const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t k = 0; k < weights.size() && k < names.size(); ++k) {
    const double w = weights[k];
    if (std::abs(w) < 0.01) continue;  // what a reader would round away
    if (text.empty())
      text += formatted(w < 0 ? "−%.2f " : "%.2f ", std::abs(w));
    else
      text += formatted(w < 0 ? " − %.2f " : " + %.2f ", std::abs(w));
    text += names[k];
  }
  return text.empty() ? "0" : text;
}

std::string describe(const ArchiCalibrationResult& r) {
  static constexpr const char* kStatus[] = {"solved",         "too few readings", "not finite",
                                            "unreachable",    "unobservable",     "not converged",
                                            "invalid options"};
  std::string text = "self-calibration: ";
  text += kStatus[static_cast<int>(r.status)];
  if (!r.reason.empty()) text += ": " + r.reason;
  text += "\n";
  if (r.status == CalibrationStatus::kSolved || r.status == CalibrationStatus::kNotConverged) {
    text += r.gauge == OffsetGauge::kZeroMean
                ? std::string("offsets (mm, zero mean: the common offset is not observable)")
                : formatted(
                      "offsets (mm, relative to drive %.0f: the common offset is not "
                      "observable)",
                      r.reference_drive + 1);
    text += "\n";
    for (int i = 0; i < kDriveCount; ++i)
      text +=
          formatted("  o%.0f = %+.4f ± %.4f\n", i + 1, 1e3 * r.offsets[i], 1e3 * r.offset_sigma[i]);
    if (r.arm_length_sigma > 0.0)
      text += formatted("  L = %.6f m ± %.1f µm\n", r.arm_length, 1e6 * r.arm_length_sigma);
    if (r.half_width_sigma > 0.0)
      text += formatted("  d = %.6f m ± %.1f µm\n", r.half_width, 1e6 * r.half_width_sigma);
    text +=
        formatted("loop-closure residual RMS: %.2f µm before, %.2f µm after (%.0f iterations)\n",
                  1e6 * r.rms_before, 1e6 * r.rms_after, r.iterations);
  }
  if (r.singular_values.size()) {
    text += "singular values (m/m):";
    for (int k = 0; k < r.singular_values.size(); ++k)
      text += formatted(" %.3g", r.singular_values(k));
    text += formatted("; observable rank %.0f of %.0f, condition %.3g\n", r.observable_rank,
                      static_cast<double>(r.parameter_names.size()), r.condition_number);
  }
  for (const UnobservableDirection& u : r.unobservable)
    text += "unobservable: " + describeDirection(u.weights, r.parameter_names) +
            (u.gauge ? " (the common offset: fixed by the gauge)\n" : "\n");
  return text;
}

}  // namespace nacelle::calibration
