#include "rl/policy.hpp"

#include <stdexcept>

namespace mdpo::rl {

template <class T>
TanhGaussianPolicy<T>::TanhGaussianPolicy(const PolicyConfig& config, nn::Rng& rng,
                                          const std::string& name)
    : config_(config) {
  if (config.obs_dim <= 0 || config.act_dim <= 0 || config.hidden.empty()) {
    throw std::invalid_argument(name + ": observation and action sizes and at least one hidden " +
                                "layer are needed");
  }
  if (!(config.squash_eps >= 0 && config.squash_eps < 1)) {
    throw std::invalid_argument(name + ": squash_eps must be in [0, 1)");
  }
  if (!(config.mean_bound >= 0)) throw std::invalid_argument(name + ": mean_bound must be >= 0");
  if (!(config.log_std_max > kTanhLogStdMin && config.log_std_max <= 2)) {
    throw std::invalid_argument(name + ": log_std_max must be in (-5, 2]");
  }
  if (!(config.log_std_min >= kClampLogStdMin && config.log_std_min < config.log_std_max)) {
    throw std::invalid_argument(name + ": log_std_min must be in [-20, log_std_max)");
  }
  if (!log_std_min_fits(config.log_std_bound, config.log_std_min)) {
    throw std::invalid_argument(name + ": log_std_min is the clamp's; tanh's range starts at -5");
  }
  std::vector<Index> sizes = {config.obs_dim};
  sizes.insert(sizes.end(), config.hidden.begin(), config.hidden.end());
  trunk_ = nn::MLP<T>(sizes, name + ".trunk", rng, /*relu_last=*/true);
  mu_head_ = nn::Linear<T>(sizes.back(), config.act_dim, name + ".mu", rng);
  log_std_head_ = nn::Linear<T>(sizes.back(), config.act_dim, name + ".log_std", rng);
}

template <class T>
PolicyDist<T> TanhGaussianPolicy<T>::dist(Tape<T>& t, Var<T> obs, Grad grad) {
  if (obs.cols() != config_.obs_dim) {
    throw std::invalid_argument("policy: observations have " + std::to_string(obs.cols()) +
                                " columns, the policy takes " + std::to_string(config_.obs_dim));
  }
  Var<T> h = trunk_(t, obs, grad);
  Var<T> mu = bound_mean(mu_head_(t, h, false, grad));
  return {mu, bound_log_std(log_std_head_(t, h, false, grad)), T(config_.squash_eps)};
}

template <class T>
Var<T> TanhGaussianPolicy<T>::bound_mean(Var<T> raw) const {
  if (config_.mean_bound <= 0) return raw;
  return ad::clamp(raw, T(-config_.mean_bound), T(config_.mean_bound));
}

template <class T>
Var<T> TanhGaussianPolicy<T>::bound_log_std(Var<T> raw) const {
  if (config_.log_std_bound == LogStdBound::kClamp) {
    return ad::clamp(raw, T(config_.log_std_min), T(config_.log_std_max));
  }
  const T half_range = T(0.5 * (config_.log_std_max - kTanhLogStdMin));
  return (ad::tanh(raw) + T(1)) * half_range + T(kTanhLogStdMin);
}

template <class T>
PolicySample<T> TanhGaussianPolicy<T>::sample(Tape<T>& t, Var<T> obs, Var<T> eps, Grad grad) {
  return sample_of(dist(t, obs, grad), obs, eps);
}

template <class T>
PolicySample<T> TanhGaussianPolicy<T>::sample_beside(Tape<T>& t, Var<T> obs, Var<T> eps,
                                                     TanhGaussianPolicy& other,
                                                     PolicyDist<T>& other_dist) {
  if (obs.cols() != config_.obs_dim || other.config_.obs_dim != config_.obs_dim ||
      other.config_.act_dim != config_.act_dim ||
      other.config_.log_std_bound != config_.log_std_bound) {
    throw std::invalid_argument("policy: sample_beside needs two policies of the same shape");
  }
  const Index a = config_.act_dim;
  Var<T> h = nn::forward_pair(t, trunk_, other.trunk_, obs, Grad::kTrain, Grad::kFrozen);
  auto heads = [&](nn::Linear<T>& mine, nn::Linear<T>& theirs) {  // [mine(h) theirs(h_k)]
    return ad::linear_pair(h, t.param(mine.weight), t.param(mine.bias), t.frozen(theirs.weight),
                           t.frozen(theirs.bias), false);
  };
  Var<T> mu = heads(mu_head_, other.mu_head_);
  Var<T> raw = heads(log_std_head_, other.log_std_head_);
  other_dist = {other.bound_mean(ad::slice_cols(mu, a, a)),
                other.bound_log_std(ad::slice_cols(raw, a, a)), T(other.config_.squash_eps)};
  return sample_of({bound_mean(ad::slice_cols(mu, 0, a)), bound_log_std(ad::slice_cols(raw, 0, a)),
                    T(config_.squash_eps)},
                   obs, eps);
}

template <class T>
PolicySample<T> TanhGaussianPolicy<T>::sample_of(const PolicyDist<T>& d, Var<T> obs,
                                                 Var<T> eps) const {
  if (eps.rows() != obs.rows() || eps.cols() != config_.act_dim) {
    throw std::invalid_argument("policy: noise is " + ad::shape_of(eps.value()) + ", expected " +
                                ad::shape_str(obs.rows(), config_.act_dim));
  }
  Var<T> u = d.mu + ad::exp(d.log_std) * eps;  // reparameterization
  Var<T> lp = squashed_log_prob_dims(u, d);
  return {d, u, ad::tanh(u), lp, ad::row_sum(lp)};
}

template <class T>
Var<T> TanhGaussianPolicy<T>::deterministic_action(Tape<T>& t, Var<T> obs) {
  return ad::tanh(dist(t, obs, Grad::kFrozen).mu);
}

template <class T>
nn::ParameterSet<T> TanhGaussianPolicy<T>::parameters() {
  nn::ParameterSet<T> set = trunk_.parameters();
  set.append(mu_head_.parameters());
  set.append(log_std_head_.parameters());
  return set;
}

template <class T>
nn::ConstParameterList<T> TanhGaussianPolicy<T>::parameters() const {
  nn::ConstParameterList<T> list = trunk_.parameters();
  for (const nn::ConstParameterList<T>& head :
       {mu_head_.parameters(), log_std_head_.parameters()}) {
    list.insert(list.end(), head.begin(), head.end());
  }
  return list;
}

template <class T>
Var<T> squashed_log_prob_dims(Var<T> u, const PolicyDist<T>& dist) {
  return ad::tanh_gaussian_log_prob(u, dist.mu, dist.log_std, dist.squash_eps);
}

template class TanhGaussianPolicy<float>;
template class TanhGaussianPolicy<double>;
template Var<float> squashed_log_prob_dims(Var<float>, const PolicyDist<float>&);
template Var<double> squashed_log_prob_dims(Var<double>, const PolicyDist<double>&);

void policy_action(TanhGaussianPolicy<float>& policy, Tape<float>& t, const Matrix<float>& obs,
                   const Matrix<float>& eps, bool deterministic, Matrix<float>& action) {
  t.reset();
  Var<float> o = t.input(obs);
  action = deterministic ? policy.deterministic_action(t, o).value()
                         : policy.sample(t, o, t.input(eps), nn::Grad::kFrozen).action.value();
}

}  // namespace mdpo::rl
