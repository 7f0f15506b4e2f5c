// How far bf16 products move a SAC update from fp32's, on a trained run's own state: issue 13's
// open question (bf16 slowed SAC's learning on Walker2d), measured without training. From a
// run's checkpoint.bin it takes the networks, alpha and the replay buffer, and for each of N
// batches of 256 computes, in fp32 and then in bf16 (same batch, same noise):
//   - the critics' gradient of the critic loss and the policy's gradient of the actor loss;
//   - Q1(s, a) and its TD error y - Q1(s, a), y from the target critics (fp32).
// It prints bf16's error against fp32 next to two yardsticks: the minibatch noise (the fp32
// gradients of consecutive batches) and the TD error itself.
//   build/bench/bf16_error RUN_DIR [BATCHES [all|forward|backward]]
// (forward: bf16 in the forward pass's products only; backward: in the backward's only)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "autodiff/gemm.hpp"
#include "rl/losses.hpp"
#include "rl/policy.hpp"
#include "rl/replay_buffer.hpp"

namespace {

using namespace mdpo;
using ad::Index;
using ad::Matrix;
using Vec = std::vector<double>;

Vec flat_grad(const nn::ParameterSet<float>& set) {
  Vec g;
  for (ad::Param<float>* p : set)
    for (Index e = 0; e < p->grad.size(); ++e) g.push_back(p->grad(e));
  return g;
}

double dot(const Vec& a, const Vec& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }
double rel_diff(const Vec& a, const Vec& b) {  // |a - b| / |b|
  Vec d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return norm(d) / norm(b);
}
double cosine(const Vec& a, const Vec& b) { return dot(a, b) / (norm(a) * norm(b)); }

struct Nets {
  rl::TanhGaussianPolicy<float> policy;
  nn::MLP<float> q1, q2, q1_target, q2_target;
};

Nets load_nets(const nn::TensorArchive& a, Index obs_dim, Index act_dim) {
  std::vector<Index> hidden;
  for (int i = 0; a.contains("actor.trunk." + std::to_string(i) + ".weight"); ++i)
    hidden.push_back(a.shape("actor.trunk." + std::to_string(i) + ".weight").second);
  nn::Rng rng(0);  // every value is loaded over the initial one
  std::vector<Index> q_sizes = {obs_dim + act_dim};
  q_sizes.insert(q_sizes.end(), hidden.begin(), hidden.end());
  q_sizes.push_back(1);
  Nets n{rl::TanhGaussianPolicy<float>({obs_dim, act_dim, hidden}, rng),
         nn::MLP<float>(q_sizes, "q1", rng), nn::MLP<float>(q_sizes, "q2", rng),
         nn::MLP<float>(q_sizes, "q1", rng), nn::MLP<float>(q_sizes, "q2", rng)};
  nn::load_parameters(a, "", n.policy.parameters());
  nn::load_parameters(a, "", n.q1.parameters());
  nn::load_parameters(a, "", n.q2.parameters());
  nn::load_parameters(a, "target.", n.q1_target.parameters());
  nn::load_parameters(a, "target.", n.q2_target.parameters());
  return n;
}

struct Step {  // one batch in one precision
  Vec critic_grad, actor_grad;
  Matrix<float> q1;  // B x 1
};

// The products of the forward pass in precision `fwd`, those of the backward in `bwd` (each
// product reads the precision when it runs).
Step step(Nets& n, const rl::Batch<float>& b, const Matrix<float>& eps,
          const Matrix<float>& eps_next, float alpha, float gamma, ad::Precision fwd,
          ad::Precision bwd) {
  ad::Tape<float> t;
  Step s;
  nn::ParameterSet<float> critics = n.q1.parameters();
  critics.append(n.q2.parameters());
  critics.zero_grad();
  ad::set_precision(fwd);
  ad::Var<float> critic_loss = rl::sac_critic_loss(
      t, b, n.policy, {n.q1, n.q2, n.q1_target, n.q2_target}, alpha, gamma, eps_next);
  ad::set_precision(bwd);
  t.backward(critic_loss);
  s.critic_grad = flat_grad(critics);
  n.policy.parameters().zero_grad();
  ad::set_precision(fwd);
  ad::Var<float> obs = t.input(b.obs);
  rl::PolicySample<float> sample = n.policy.sample(t, obs, t.input(eps));
  ad::Var<float> actor_loss = rl::sac_actor_loss(t, obs, sample, n.q1, n.q2, alpha);
  ad::set_precision(bwd);
  t.backward(actor_loss);
  s.actor_grad = flat_grad(n.policy.parameters());
  t.reset();
  ad::set_precision(fwd);
  s.q1 = n.q1(t, ad::concat_cols(t.input(b.obs), t.input(b.actions)), nn::Grad::kFrozen).value();
  return s;
}

// The TD target r + gamma (1 - d) (min_j Q'_j(s', a') - alpha log pi(a'|s')), in fp32.
Matrix<float> td_target(Nets& n, const rl::Batch<float>& b, const Matrix<float>& eps_next,
                        float alpha, float gamma) {
  ad::Tape<float> t;
  ad::Var<float> next = t.input(b.next_obs);
  rl::PolicySample<float> s = n.policy.sample(t, next, t.input(eps_next), nn::Grad::kFrozen);
  ad::Var<float> x = ad::concat_cols(next, s.action);
  Matrix<float> q = n.q1_target(t, x, nn::Grad::kFrozen)
                        .value()
                        .cwiseMin(n.q2_target(t, x, nn::Grad::kFrozen).value());
  Matrix<float> not_done = Matrix<float>::Ones(b.size(), 1) - b.terminated;
  return b.rewards + gamma * not_done.cwiseProduct(q - alpha * s.log_prob.value());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 4 ? argv[3] : "all";
  if (argc < 2 || argc > 4 || (mode != "all" && mode != "forward" && mode != "backward")) {
    std::fprintf(stderr, "usage: bf16_error RUN_DIR [BATCHES [all|forward|backward]]\n");
    return 2;
  }
  constexpr ad::Precision fp32 = ad::Precision::fp32, bf16 = ad::Precision::bf16;
  std::string why;
  if (!ad::bf16_supported(&why)) {
    std::fprintf(stderr, "bf16_error: %s\n", why.c_str());
    return 2;
  }
  char* end = nullptr;
  const long batches_arg = argc >= 3 ? std::strtol(argv[2], &end, 10) : 20;
  if ((argc >= 3 && *end != '\0') || batches_arg < 2 || batches_arg > 100000) {
    std::fprintf(stderr, "bf16_error: BATCHES must be an integer in [2, 100000], got '%s'\n",
                 argv[2]);
    return 2;
  }
  const int batches = static_cast<int>(batches_arg);
  try {
    const std::string path = std::string(argv[1]) + "/checkpoint.bin";
    nn::TensorArchive a = nn::TensorArchive::load(path);
    if (!a.contains("log_alpha") || a.contains("log_lambda")) {
      std::fprintf(stderr, "bf16_error: %s: not a SAC run's checkpoint (it takes SAC's losses)\n",
                   path.c_str());
      return 2;
    }
    const auto [size, obs_dim] = a.shape("replay.obs");
    const Index act_dim = a.shape("replay.actions").second;
    rl::ReplayBuffer buffer(size + 1, obs_dim, act_dim);  // room for its next slot
    buffer.load(a, "replay");
    Nets n = load_nets(a, obs_dim, act_dim);
    Matrix<float> log_alpha(1, 1);
    a.get("log_alpha", log_alpha);
    const float alpha = std::exp(log_alpha(0)), gamma = 0.99f;
    nn::Rng rng(1);
    rl::Batch<float> b;
    Matrix<float> eps(256, act_dim), eps_next(256, act_dim);
    Vec prev_c, prev_a, sum_c, sum_c16, sum_a, sum_a16;  // sums over the batches
    auto add = [](Vec& sum, const Vec& g) {
      sum.resize(g.size(), 0.0);
      for (std::size_t i = 0; i < g.size(); ++i) sum[i] += g[i];
    };
    double c_err = 0, a_err = 0, c_cos = 0, a_cos = 0, c_noise = 0, a_noise = 0;
    double q_err = 0, q_bias = 0, td_err = 0, q_abs = 0;
    double sq_c = 0, sq_a = 0, sq_ec = 0, sq_ea = 0;  // sums of squared norms
    for (int k = 0; k < batches; ++k) {
      buffer.sample(rng, 256, false, b);
      rng.fill_normal(eps);
      rng.fill_normal(eps_next);
      Step f = step(n, b, eps, eps_next, alpha, gamma, fp32, fp32);
      Matrix<float> y = td_target(n, b, eps_next, alpha, gamma);
      Step h = step(n, b, eps, eps_next, alpha, gamma, mode == "backward" ? fp32 : bf16,
                    mode == "forward" ? fp32 : bf16);
      c_err += rel_diff(h.critic_grad, f.critic_grad) / batches;
      a_err += rel_diff(h.actor_grad, f.actor_grad) / batches;
      c_cos += cosine(h.critic_grad, f.critic_grad) / batches;
      a_cos += cosine(h.actor_grad, f.actor_grad) / batches;
      if (k > 0) {
        c_noise += rel_diff(f.critic_grad, prev_c) / (batches - 1);
        a_noise += rel_diff(f.actor_grad, prev_a) / (batches - 1);
      }
      prev_c = f.critic_grad, prev_a = f.actor_grad;
      add(sum_c, f.critic_grad), add(sum_c16, h.critic_grad);
      add(sum_a, f.actor_grad), add(sum_a16, h.actor_grad);
      sq_c += dot(f.critic_grad, f.critic_grad), sq_a += dot(f.actor_grad, f.actor_grad);
      const double ec = rel_diff(h.critic_grad, f.critic_grad) * norm(f.critic_grad);
      const double ea = rel_diff(h.actor_grad, f.actor_grad) * norm(f.actor_grad);
      sq_ec += ec * ec, sq_ea += ea * ea;
      q_err += (h.q1 - f.q1).cwiseAbs().mean() / batches;
      q_bias += (h.q1 - f.q1).mean() / batches;
      td_err += (y - f.q1).cwiseAbs().mean() / batches;
      q_abs += f.q1.cwiseAbs().mean() / batches;
    }
    std::printf(
        "%s: %lld transitions, alpha %.4f, %d batches of 256 (means over batches), "
        "bf16 in the %s products\n",
        argv[1], static_cast<long long>(buffer.size()), alpha, batches,
        mode == "all" ? "forward and backward" : mode.c_str());
    std::printf(
        "critic gradient: bf16 vs fp32 |g_bf16 - g|/|g| %.4f, cosine %.5f; "
        "minibatch noise |g_k - g_k-1|/|g_k-1| %.4f\n",
        c_err, c_cos, c_noise);
    std::printf(
        "actor gradient:  bf16 vs fp32 |g_bf16 - g|/|g| %.4f, cosine %.5f; "
        "minibatch noise %.4f\n",
        a_err, a_cos, a_noise);
    // Coherence over the K batches, |sum_k x_k| / sqrt(sum_k |x_k|^2): about 1 for independent
    // x_k, sqrt(K) for a constant one. bf16's error e_k = g_bf16 - g as coherent as g itself
    // would be a bias on the same scale as the signal; about 1, noise that averages out.
    auto coherence = [&](const Vec& sum_x, double sum_sq) {
      return norm(sum_x) / std::sqrt(sum_sq);
    };
    Vec err_c(sum_c.size()), err_a(sum_a.size());
    for (std::size_t i = 0; i < err_c.size(); ++i) err_c[i] = sum_c16[i] - sum_c[i];
    for (std::size_t i = 0; i < err_a.size(); ++i) err_a[i] = sum_a16[i] - sum_a[i];
    std::printf(
        "coherence over %d batches (1: independent, %.1f: constant): critic gradient %.2f,"
        " its bf16 error %.2f; actor gradient %.2f, its bf16 error %.2f\n",
        batches, std::sqrt(batches), coherence(sum_c, sq_c), coherence(err_c, sq_ec),
        coherence(sum_a, sq_a), coherence(err_a, sq_ea));
    std::printf(
        "Q1(s,a): mean |Q| %.2f, mean |Q_bf16 - Q| %.4f (mean Q_bf16 - Q %.4f), "
        "mean |TD error| %.4f\n",
        q_abs, q_err, q_bias, td_err);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bf16_error: %s\n", e.what());
    return 2;
  }
  return 0;
}
