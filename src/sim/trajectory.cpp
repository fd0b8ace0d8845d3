// Analytic functions, the time warp and trajectory evaluation (positions, Euler angles and
// their exact derivatives; angular rate from the ZYX Euler-rate map).
#include "pointwise_lio/sim/trajectory.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace pointwise_lio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;

/// n-th derivative of sin(x) is sin(x + n pi / 2).
double sinDerivative(int n, double x) { return std::sin(x + 0.5 * kPi * n); }

/// n-th derivative of e(tau) = (1 - cos(k tau)) / 2.
double windowDerivative(int n, double k, double tau) {
  if (n == 0) return 0.5 * (1.0 - std::cos(k * tau));
  return -0.5 * std::pow(k, n) * std::cos(k * tau + 0.5 * kPi * n);
}

double binomial(int n, int j) { return (j == 0 || j == n) ? 1.0 : (n == 2 ? 2.0 : 3.0); }

}  // namespace

ScalarFunction& ScalarFunction::constant(double c) {
  c0_ += c;
  return *this;
}

ScalarFunction& ScalarFunction::linear(double slope) {
  c1_ += slope;
  return *this;
}

ScalarFunction& ScalarFunction::sinusoid(double amplitude, double freq_hz, double phase) {
  terms_.push_back({Kind::kSinusoid, amplitude, 2.0 * kPi * freq_hz, phase, 0.0, 0.0});
  return *this;
}

ScalarFunction& ScalarFunction::smoothRamp(double total, double start, double duration) {
  if (duration <= 0.0) throw std::invalid_argument("smoothRamp: duration must be > 0");
  terms_.push_back({Kind::kRamp, 2.0 * total / duration, 2.0 * kPi / duration, 0.0, start,
                    duration});
  return *this;
}

ScalarFunction& ScalarFunction::windowedSinusoid(double amplitude, double freq_hz, double start,
                                                 double duration) {
  if (duration <= 0.0) throw std::invalid_argument("windowedSinusoid: duration must be > 0");
  // Whole half-cycles in the window: the burst and its acceleration vanish at both ends.
  const double half_cycles = std::max(1.0, std::round(2.0 * freq_hz * duration));
  terms_.push_back({Kind::kBurst, amplitude, kPi * half_cycles / duration, 0.0, start,
                    duration});
  return *this;
}

double ScalarFunction::derivative(int order, double s) const {
  if (order < 0 || order > 3) throw std::invalid_argument("derivative: order must be 0..3");
  double value = order == 0 ? c0_ + c1_ * s : (order == 1 ? c1_ : 0.0);
  for (const Term& term : terms_) {
    switch (term.kind) {
      case Kind::kSinusoid:
        value += term.amplitude * std::pow(term.omega, order) *
                 sinDerivative(order, term.omega * s + term.phase);
        break;
      case Kind::kRamp: {
        const double tau = s - term.start;
        const double k = term.omega, rate = term.amplitude;
        if (tau >= term.duration) {
          if (order == 0) value += 0.5 * rate * term.duration;
        } else if (tau > 0.0) {
          if (order == 0) value += rate * (0.5 * tau - std::sin(k * tau) / (2.0 * k));
          if (order > 0) value += rate * windowDerivative(order - 1, k, tau);
        }
        break;
      }
      case Kind::kBurst: {
        const double tau = s - term.start;
        if (tau <= 0.0 || tau >= term.duration) break;
        const double k = 2.0 * kPi / term.duration;
        double sum = 0.0;  // Leibniz rule for e(tau) * sin(omega tau)
        for (int j = 0; j <= order; ++j) {
          sum += binomial(order, j) * windowDerivative(j, k, tau) *
                 std::pow(term.omega, order - j) * sinDerivative(order - j, term.omega * tau);
        }
        value += term.amplitude * sum;
        break;
      }
    }
  }
  return value;
}

Eigen::Vector3d TimeWarp::evaluate(double t) const {
  const double tau = t - static_s;
  if (ramp_s <= 0.0) return Eigen::Vector3d(tau, 1.0, 0.0);  // moving start: s = t - static_s
  if (tau <= 0.0) return Eigen::Vector3d::Zero();
  if (tau >= ramp_s) return Eigen::Vector3d(0.5 * ramp_s + (tau - ramp_s), 1.0, 0.0);
  const double x = kPi * tau / ramp_s;
  return Eigen::Vector3d(0.5 * tau - ramp_s / (2.0 * kPi) * std::sin(x),
                         0.5 * (1.0 - std::cos(x)), 0.5 * kPi / ramp_s * std::sin(x));
}

Trajectory::Trajectory(TrajectoryShape shape, TimeWarp warp)
    : shape_(std::move(shape)), warp_(warp) {}

void Trajectory::angles(double s, Eigen::Vector3d& angles, Eigen::Vector3d& angles_ds) const {
  const ScalarFunction& px = shape_.path_x;
  const ScalarFunction& py = shape_.path_y;
  const double x1 = px.derivative(1, s), y1 = py.derivative(1, s);
  const double x2 = px.derivative(2, s), y2 = py.derivative(2, s);
  const double d2 = x1 * x1 + y1 * y1;
  const double cross = x1 * y2 - y1 * x2;
  // Heading follows the track tangent.
  double yaw = std::atan2(y1, x1), yaw_ds = cross / d2;
  // Coordinated-turn bank: roll = atan(gain * a_lateral / g), a_lateral = cross / |tangent|.
  double roll = 0.0, roll_ds = 0.0;
  if (shape_.bank_gain != 0.0) {
    const double x3 = px.derivative(3, s), y3 = py.derivative(3, s);
    const double d = std::sqrt(d2), d_ds = (x1 * x2 + y1 * y2) / d;
    const double cross_ds = x1 * y3 - y1 * x3;
    const double q = shape_.bank_gain * cross / (d * kGravity);
    const double q_ds = shape_.bank_gain * (cross_ds * d - cross * d_ds) / (d2 * kGravity);
    roll = std::atan(q);
    roll_ds = q_ds / (1.0 + q * q);
  }
  angles = Eigen::Vector3d(yaw + shape_.yaw(s), shape_.pitch(s), roll + shape_.roll(s));
  angles_ds = Eigen::Vector3d(yaw_ds + shape_.yaw.derivative(1, s), shape_.pitch.derivative(1, s),
                              roll_ds + shape_.roll.derivative(1, s));
}

namespace {

Eigen::Quaterniond eulerZyx(const Eigen::Vector3d& ypr) {
  return Eigen::AngleAxisd(ypr.x(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(ypr.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(ypr.z(), Eigen::Vector3d::UnitX());
}

}  // namespace

TrajectorySample Trajectory::evaluate(double t) const {
  const Eigen::Vector3d w = warp_.evaluate(t);
  const double s = w.x(), s_dot = w.y(), s_ddot = w.z();
  Eigen::Vector3d p, p1, p2;
  for (int order = 0; order < 3; ++order) {
    const Eigen::Vector3d d(shape_.path_x.derivative(order, s) + shape_.dx.derivative(order, s),
                            shape_.path_y.derivative(order, s) + shape_.dy.derivative(order, s),
                            shape_.z.derivative(order, s));
    (order == 0 ? p : (order == 1 ? p1 : p2)) = d;
  }
  TrajectorySample out;
  out.t = t;
  out.p_world_imu = p;
  out.v_world = p1 * s_dot;
  out.a_world = p2 * s_dot * s_dot + p1 * s_ddot;  // chain rule through s(t)
  Eigen::Vector3d ypr, ypr_ds;
  angles(s, ypr, ypr_ds);
  out.q_world_imu = eulerZyx(ypr);
  const Eigen::Vector3d rates = ypr_ds * s_dot;  // yaw, pitch, roll rates
  const double sp = std::sin(ypr.y()), cp = std::cos(ypr.y());
  const double sr = std::sin(ypr.z()), cr = std::cos(ypr.z());
  // ZYX Euler-rate map: omega_imu = Rx^T Ry^T (0,0,yaw') + Rx^T (0,pitch',0) + (roll',0,0).
  out.omega_imu = Eigen::Vector3d(rates.z() - rates.x() * sp,
                                  rates.y() * cr + rates.x() * sr * cp,
                                  -rates.y() * sr + rates.x() * cr * cp);
  return out;
}

void Trajectory::pose(double t, Eigen::Quaterniond& q_world_imu,
                      Eigen::Vector3d& p_world_imu) const {
  const double s = warp_.evaluate(t).x();
  p_world_imu = Eigen::Vector3d(shape_.path_x(s) + shape_.dx(s), shape_.path_y(s) + shape_.dy(s),
                                shape_.z(s));
  Eigen::Vector3d ypr, ypr_ds;
  angles(s, ypr, ypr_ds);
  q_world_imu = eulerZyx(ypr);
}

}  // namespace pointwise_lio::sim
