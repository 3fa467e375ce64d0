// act/vehicle/wind.hpp: the wind the simulated multicopter flies in (act_vehicle_sim).
//
// Wind (NED, m/s) = a constant mean + gusts. Each gust axis is a first-order Gauss-Markov
// (Ornstein-Uhlenbeck) process with standard deviation sigma and correlation time tau,
// sampled exactly at the step dt:
//     g[k+1] = g[k] e^(-dt/tau) + sigma sqrt(1 - e^(-2 dt/tau)) n[k],   n ~ N(0, 1)
// (the discrete form of the Dryden-like low-pass of white noise; stationary std = sigma).
// The normal draws come from a seeded 64-bit Mersenne Twister through our own Box-Muller
// transform, so a seed gives the same wind on every standard library. step() is noexcept
// and allocates nothing.
#pragma once

#include <act/core/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>

namespace act::vehicle {

template <typename Scalar = double>
struct WindParams {
  /// Mean wind, NED, m/s (the direction the air moves to). Default calm.
  Eigen::Matrix<Scalar, 3, 1> mean_ned = Eigen::Matrix<Scalar, 3, 1>::Zero();
  /// Gust standard deviation per horizontal axis, m/s (0 = no gusts).
  Scalar gust_std = 0;
  /// Gust standard deviation on the vertical axis as a fraction of gust_std (vertical gusts
  /// are weaker near the ground). Default 0.3.
  Scalar vertical_ratio = Scalar(0.3);
  /// Gust correlation time, s. Default 2 s.
  Scalar gust_tau = 2;
  /// Seed of the gust generator.
  std::uint64_t seed = 1;

  void validate() const {
    if (!mean_ned.allFinite()) throw InvalidParameter("mean_ned", "must be finite");
    if (!(gust_std >= 0) || !std::isfinite(gust_std)) throw InvalidParameter("gust_std", "must be finite and >= 0 m/s");
    if (!(vertical_ratio >= 0 && vertical_ratio <= 1)) throw InvalidParameter("vertical_ratio", "must be in [0, 1]");
    if (!(gust_tau > 0) || !std::isfinite(gust_tau)) throw InvalidParameter("gust_tau", "must be finite and > 0 s");
  }
};

template <typename Scalar = double>
class Wind {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  explicit Wind(const WindParams<Scalar>& p = {}) : p_(p), rng_(p.seed) {
    p_.validate();
    reset();
  }

  const WindParams<Scalar>& params() const { return p_; }

  /// Restarts the gust process at zero gust with the seed.
  void reset() noexcept {
    rng_.seed(p_.seed);
    gust_.setZero();
    have_spare_ = false;
  }

  /// Advances the gusts by dt (s) and returns the wind now (NED, m/s).
  Vec3 step(Scalar dt) noexcept {
    if (p_.gust_std > 0 && dt > 0) {
      if (dt != dt_) {  // the step's constants, once per step size
        dt_ = dt;
        phi_ = std::exp(-dt / p_.gust_tau);
        q_ = std::sqrt(std::max(Scalar(0), Scalar(1) - phi_ * phi_));
      }
      const Scalar s[3] = {p_.gust_std, p_.gust_std, p_.gust_std * p_.vertical_ratio};
      for (int i = 0; i < 3; ++i) gust_[i] = phi_ * gust_[i] + s[i] * q_ * normal();
    }
    return current();
  }

  /// The wind now (NED, m/s): mean + gust.
  Vec3 current() const noexcept { return p_.mean_ned + gust_; }

 private:
  // Box-Muller on 53-bit uniforms in (0, 1]; one spare kept.
  Scalar normal() noexcept {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (double(rng_() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
    const double u2 = double(rng_() >> 11) * (1.0 / 9007199254740992.0);
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925 * u2;
    spare_ = Scalar(r * std::sin(a));
    have_spare_ = true;
    return Scalar(r * std::cos(a));
  }

  WindParams<Scalar> p_;
  std::mt19937_64 rng_;
  Vec3 gust_ = Vec3::Zero();
  Scalar spare_ = 0;
  bool have_spare_ = false;
  Scalar dt_ = -1, phi_ = 0, q_ = 0;
};

}  // namespace act::vehicle
