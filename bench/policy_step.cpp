// How far the policy moves in its next gradient steps from a run's checkpoint: issue 12's open
// question (MDPO-Auto learns slower than SAC on Walker2d), asked of MDPO's trust region. It loads
// a run (config.json, checkpoint.bin: the agent and its replay buffer), takes UPDATES gradient
// steps on batches from that buffer (no new env steps: a diagnostic, not training), and prints
// how far pi_n is from pi_0 after n steps, over 4096 states of the buffer: KL(pi_0 || pi_n) of
// the pre-squash Gaussians (tanh is one-to-one, so the squashed policies' KL too; a state where
// sigma is tiny can dominate the mean, hence the median), and the moves of the deterministic
// action tanh(mu) and of log sigma; and the gain in Q1_0(s, tanh(mu)), the deterministic
// action's value by the critic the checkpoint holds. Flags after the run's
// folder override its settings (mdpo train's names), e.g. --bregman-step to ask how a weaker or
// stronger trust region would move the same policy.
//   build/bench/policy_step RUN_DIR [UPDATES] [--flag value ...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rl/algorithms.hpp"
#include "rl/config.hpp"
#include "rl/replay_buffer.hpp"

namespace {

using namespace mdpo;
using ad::Index;
using ad::Matrix;

struct Gaussians {
  Matrix<float> mu, log_std;  // S x A
};

Gaussians gaussians(rl::TanhGaussianPolicy<float>& policy, const Matrix<float>& states) {
  ad::Tape<float> t;
  rl::PolicyDist<float> d = policy.dist(t, t.input(states), nn::Grad::kFrozen);
  return {d.mu.value(), d.log_std.value()};
}

struct Moved {
  double kl_mean, kl_median;  // KL(p || q) per state, summed over the action dimensions
  double action;              // mean |tanh(mu_q) - tanh(mu_p)|: the deterministic action's move
  double log_std;             // mean |log_std_q - log_std_p|
};

Moved moved(const Gaussians& p, const Gaussians& q) {
  const Matrix<double> var_ratio = (2 * (p.log_std - q.log_std)).array().exp().cast<double>();
  const Matrix<double> shift = ((p.mu - q.mu).array() / q.log_std.array().exp()).cast<double>();
  const Matrix<double> kl =
      0.5 * (var_ratio.array() + shift.array().square() - 1 - var_ratio.array().log());
  std::vector<double> per_state(static_cast<std::size_t>(kl.rows()));
  for (Index i = 0; i < kl.rows(); ++i) per_state[static_cast<std::size_t>(i)] = kl.row(i).sum();
  std::nth_element(per_state.begin(), per_state.begin() + per_state.size() / 2, per_state.end());
  return {kl.rowwise().sum().mean(), per_state[per_state.size() / 2],
          (q.mu.array().tanh() - p.mu.array().tanh()).abs().mean(),
          (q.log_std - p.log_std).cwiseAbs().mean()};
}

// Q1 as the checkpoint holds it (the critic at step 0, held fixed): the mean of
// Q1_0(s, tanh(mu(s))) over the states measures how far the steps improved the deterministic
// policy by the critic it started from.
double mean_q(nn::MLP<float>& q1, const Matrix<float>& states, const Gaussians& g) {
  ad::Tape<float> t;
  const Matrix<float> action = g.mu.array().tanh();
  return q1(t, ad::concat_cols(t.input(states), t.input(action)), nn::Grad::kFrozen).value().mean();
}

nn::MLP<float> critic_at_start(const nn::TensorArchive& a, const rl::AgentConfig& ac) {
  std::vector<Index> sizes = {ac.obs_dim + ac.act_dim};
  sizes.insert(sizes.end(), ac.hidden.begin(), ac.hidden.end());
  sizes.push_back(1);
  nn::Rng rng(0);  // every value is loaded over the initial one
  nn::MLP<float> q1(sizes, "q1", rng);
  nn::load_parameters(a, "", q1.parameters());
  return q1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: policy_step RUN_DIR [UPDATES] [--flag value ...]\n");
    return 2;
  }
  const std::string dir = argv[1];
  int first_flag = 2;
  long updates = 2000;
  if (argc > 2 && argv[2][0] != '-') {
    char* end = nullptr;
    updates = std::strtol(argv[2], &end, 10);
    if (*end != '\0' || updates < 1 || updates > 1000000) {
      std::fprintf(stderr, "policy_step: UPDATES must be an integer in [1, 1000000], got '%s'\n",
                   argv[2]);
      return 2;
    }
    first_flag = 3;
  }
  try {
    std::vector<std::string> args = {"--config", dir + "/config.json"};
    for (int i = first_flag; i < argc; ++i) args.push_back(argv[i]);
    rl::TrainConfig c = rl::parse_train_args(args);
    rl::finalize(c);
    const nn::TensorArchive a = nn::TensorArchive::load(dir + "/checkpoint.bin");
    const auto [size, obs_dim] = a.shape("replay.obs");
    const Index act_dim = a.shape("replay.actions").second;
    rl::ReplayBuffer buffer(size + 1, obs_dim, act_dim);  // room for its next slot
    buffer.load(a, "replay");
    const rl::AgentConfig ac = rl::agent_config(c, obs_dim, act_dim);
    std::unique_ptr<rl::Agent> agent =
        c.algo == rl::Algo::kSac ? rl::make_sac(ac, c.seed) : rl::make_mdpo(ac, c.seed);
    agent->load(a);

    nn::Rng rng(1);
    rl::Batch<float> b;
    buffer.sample(rng, 4096, false, b);  // the states the KL is averaged over
    const Matrix<float> states = b.obs;
    const Gaussians start = gaussians(agent->policy(), states);
    nn::MLP<float> q1_start = critic_at_start(a, ac);
    const double q_start = mean_q(q1_start, states, start);
    Matrix<float> eps(c.batch_size, act_dim), eps_next(c.batch_size, act_dim);
    std::printf("%s: %s, %lld transitions; pi_n against pi_0 over 4096 of its states\n",
                dir.c_str(), rl::name_of(c.algo), static_cast<long long>(buffer.size()));
    double coef = 0;
    for (long n = 1; n <= updates; ++n) {
      buffer.sample(rng, c.batch_size, c.timeout_terminal, b);
      rng.fill_normal(eps);
      rng.fill_normal(eps_next);
      coef = agent->update(b, eps, eps_next).coef;
      if (n == 10 || n == 100 || n % 250 == 0 || n == updates) {
        const Gaussians now = gaussians(agent->policy(), states);
        const Moved m = moved(start, now);
        std::printf(
            "  after %5ld steps: KL mean %.4f, median %.4f; |d tanh(mu)| %.4f, "
            "|d log_std| %.4f; Q1_0 gain %+.3f (%s %.4f)\n",
            n, m.kl_mean, m.kl_median, m.action, m.log_std, mean_q(q1_start, states, now) - q_start,
            agent->coef_name(), coef);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "policy_step: %s\n", e.what());
    return 2;
  }
  return 0;
}
