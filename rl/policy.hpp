// The tanh-squashed diagonal Gaussian policy of SAC, MDPO and MDPO-Auto.
//
//   trunk: obs -> 256 -> 256 (ReLU), heads mu and log_std (Linear each)
//   u = mu + exp(log_std) * eps,  a = tanh(u),  deterministic action tanh(mu)
//   log pi(a|s) = sum_i [log N(u_i; mu_i, sigma_i) - log(1 - tanh(u_i)^2 (+ squash_eps))]
#pragma once

#include <string>
#include <vector>

#include "nn/layers.hpp"

namespace mdpo::rl {

using ad::Index;
using ad::Matrix;
using ad::Tape;
using ad::Var;
using nn::Grad;

// How the log_std head's output is bounded.
enum class LogStdBound {
  kClamp,  // clamp to [-20, 2] by default, zero gradient outside (SB3, SB2, MDPO's code)
  kTanh,   // -5 + 3.5 (tanh(x) + 1), a smooth squash into [-5, 2] (CleanRL)
};

// The bottom of log sigma's range: SB3's LOG_STD_MIN when clamped (PolicyConfig::log_std_min's
// default), CleanRL's when tanh-squashed; the top is PolicyConfig::log_std_max (both libraries'
// 2 by default).
inline constexpr double kClampLogStdMin = -20, kTanhLogStdMin = -5;

// Whether a log_std_min goes with the bound: any with the clamp; with tanh, whose range starts
// at -5, only -5 or the default (so that a config with the clamp's floor -5 composes with it).
inline bool log_std_min_fits(LogStdBound bound, double log_std_min) {
  return bound == LogStdBound::kClamp || log_std_min == kClampLogStdMin ||
         log_std_min == kTanhLogStdMin;
}

struct PolicyConfig {
  Index obs_dim = 0;
  Index act_dim = 0;
  std::vector<Index> hidden = {256, 256};
  LogStdBound log_std_bound = LogStdBound::kClamp;
  // The squash term of log pi: 0 takes the exact log(1 - tanh(u)^2); eps > 0 takes
  // log(1 - a^2 + eps), as SB2, SB3 and the released MDPO code do with 1e-6, which bounds the
  // term by -log eps where tanh saturates (ad::tanh_gaussian_log_prob).
  double squash_eps = 0;
  // > 0: the pre-squash mean is clamped to [-mean_bound, mean_bound] (rlkit's and CQL's
  // MEAN_MIN/MEAN_MAX = -+9: tanh(9) is the last value float32 tells from 1, so the action
  // cannot change beyond it, while MDPO-Tsallis's l_2 still grows as cosh(2 mu); issue 31).
  double mean_bound = 0;
  // The upper end of log sigma's range ([-20, it] clamped, or [-5, it] tanh-squashed): SB3's 2
  // by default. MDPO-Tsallis's expected l_2 grows as e^(sigma^2) (rl/expected_l2.hpp): at
  // sigma = e^2 it is ~1e22, at sigma = 1 below 1 (issue 31).
  double log_std_max = 2;
  // The lower end of the clamped range (the tanh range's is kTanhLogStdMin): SB3's -20 by
  // default. The expected l_2 also grows as 1/sigma as sigma -> 0: at the floor -20 it is ~1e8
  // per dimension at mu = 0, at CleanRL's -5 below 1e2 (issue 31).
  double log_std_min = kClampLogStdMin;
};

// The Gaussian before the squash, per state: both B x A; squash_eps is its policy's.
template <class T>
struct PolicyDist {
  Var<T> mu, log_std;
  T squash_eps = T(0);
};

// A reparameterized sample at a batch of states.
template <class T>
struct PolicySample {
  PolicyDist<T> dist;
  Var<T> u;              // B x A, pre-squash
  Var<T> action;         // B x A, tanh(u), in [-1, 1]
  Var<T> log_prob_dims;  // B x A, per-dimension log-density of the squashed action
  Var<T> log_prob;       // B x 1, log pi(a|s)
};

template <class T>
class TanhGaussianPolicy {
 public:
  TanhGaussianPolicy() = default;
  TanhGaussianPolicy(const PolicyConfig& config, nn::Rng& rng, const std::string& name = "actor");

  PolicyDist<T> dist(Tape<T>& t, Var<T> obs, Grad grad = Grad::kTrain);
  // eps: B x A standard normal noise, fixed by the caller.
  PolicySample<T> sample(Tape<T>& t, Var<T> obs, Var<T> eps, Grad grad = Grad::kTrain);
  Var<T> deterministic_action(Tape<T>& t, Var<T> obs);  // tanh(mu), no gradient
  // This policy's sample at obs, and another policy's Gaussian at the same states, frozen (MDPO's
  // pi_k): the two networks as one graph of linear_pair layers, each on its own thread when
  // there are two. The same values as sample() and other.dist(..., kFrozen).
  PolicySample<T> sample_beside(Tape<T>& t, Var<T> obs, Var<T> eps, TanhGaussianPolicy& other,
                                PolicyDist<T>& other_dist);

  nn::ParameterSet<T> parameters();
  nn::ConstParameterList<T> parameters() const;
  const PolicyConfig& config() const { return config_; }

 private:
  Var<T> bound_log_std(Var<T> raw) const;
  Var<T> bound_mean(Var<T> raw) const;
  PolicySample<T> sample_of(const PolicyDist<T>& d, Var<T> obs, Var<T> eps) const;

  PolicyConfig config_;
  nn::MLP<T> trunk_;
  nn::Linear<T> mu_head_, log_std_head_;
};

// Per-dimension log-density of tanh(u) under dist: B x A. With another policy's dist (the old
// policy pi_k) at the current sample's u, gradients reach the current policy through u only.
template <class T>
Var<T> squashed_log_prob_dims(Var<T> u, const PolicyDist<T>& dist);

// Between the policy's [-1, 1] and an environment's [low, high]: one coordinate, then whole
// batches (low and high 1 x A).
inline double to_bounds(double a, double low, double high) {
  return low + (a + 1.0) * 0.5 * (high - low);
}
inline double from_bounds(double x, double low, double high) {
  return 2.0 * (x - low) / (high - low) - 1.0;
}

extern template class TanhGaussianPolicy<float>;
extern template class TanhGaussianPolicy<double>;

// The policy's deterministic or stochastic action at one observation, on a small tape of its own.
void policy_action(TanhGaussianPolicy<float>& policy, Tape<float>& tape, const Matrix<float>& obs,
                   const Matrix<float>& eps, bool deterministic, Matrix<float>& action);

}  // namespace mdpo::rl
