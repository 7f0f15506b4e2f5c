// One SAC update (SB3's order) in LibTorch C++, at the sizes of mdpo's bench_update: obs 17,
// action 6, two hidden layers of 256, batch 256, float, Adam 3e-4, tau 0.005. The critics'
// gradients are off during the actor loss (their fastest honest form).
//   usage: sac_libtorch THREADS ITERATIONS   -> prints "ms_per_update=<x>"
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

namespace {

constexpr int64_t kObs = 17, kAct = 6, kHidden = 256, kBatch = 256;

torch::nn::Sequential mlp(int64_t in, int64_t out, bool relu_last = false) {
  torch::nn::Sequential s(torch::nn::Linear(in, kHidden), torch::nn::ReLU(),
                          torch::nn::Linear(kHidden, kHidden), torch::nn::ReLU());
  if (out > 0) s->push_back(torch::nn::Linear(kHidden, out));
  if (relu_last) s->push_back(torch::nn::ReLU());
  return s;
}

struct Actor : torch::nn::Module {
  Actor()
      : trunk(register_module("trunk", mlp(kObs, 0))),
        mu(register_module("mu", torch::nn::Linear(kHidden, kAct))),
        log_std(register_module("log_std", torch::nn::Linear(kHidden, kAct))) {}
  std::pair<torch::Tensor, torch::Tensor> sample(const torch::Tensor& obs) {
    auto h = trunk->forward(obs);
    auto m = mu->forward(h), s = log_std->forward(h).clamp(-20, 2);
    auto eps = torch::randn_like(m);
    auto u = m + s.exp() * eps;
    auto logp = (-0.5 * eps.pow(2) - s - 0.5 * std::log(2 * M_PI)).sum(1, true) -
                (2 * (std::log(2.0) - u - torch::nn::functional::softplus(-2 * u))).sum(1, true);
    return {torch::tanh(u), logp};
  }
  torch::nn::Sequential trunk;
  torch::nn::Linear mu, log_std;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sac_libtorch THREADS ITERATIONS\n");
    return 2;
  }
  const int threads = std::atoi(argv[1]), iterations = std::atoi(argv[2]);
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  auto actor = std::make_shared<Actor>();
  auto q1 = mlp(kObs + kAct, 1), q2 = mlp(kObs + kAct, 1);
  auto q1_t = mlp(kObs + kAct, 1), q2_t = mlp(kObs + kAct, 1);
  std::vector<torch::Tensor> critic_params, target_params;
  for (auto& p : q1->parameters()) critic_params.push_back(p);
  for (auto& p : q2->parameters()) critic_params.push_back(p);
  for (auto& p : q1_t->parameters()) target_params.push_back(p);
  for (auto& p : q2_t->parameters()) target_params.push_back(p);
  {
    torch::NoGradGuard g;
    for (size_t i = 0; i < critic_params.size(); ++i) target_params[i].copy_(critic_params[i]);
  }
  auto log_alpha = torch::zeros({1}, torch::requires_grad());
  torch::optim::Adam actor_opt(actor->parameters(), torch::optim::AdamOptions(3e-4));
  torch::optim::Adam critic_opt(critic_params, torch::optim::AdamOptions(3e-4));
  torch::optim::Adam alpha_opt({log_alpha}, torch::optim::AdamOptions(3e-4));
  const double target_entropy = -static_cast<double>(kAct);

  const int64_t n = 100000;  // a filled replay buffer, sampled uniformly
  auto buf_obs = torch::randn({n, kObs}), buf_next = torch::randn({n, kObs});
  auto buf_act = torch::rand({n, kAct}) * 2 - 1, buf_rew = torch::randn({n, 1});
  auto buf_done = (torch::rand({n, 1}) < 0.002).to(torch::kFloat);

  auto update = [&] {
    auto idx = torch::randint(0, n, {kBatch});
    auto obs = buf_obs.index_select(0, idx), act = buf_act.index_select(0, idx);
    auto rew = buf_rew.index_select(0, idx), nxt = buf_next.index_select(0, idx);
    auto done = buf_done.index_select(0, idx);
    auto [a_pi, logp] = actor->sample(obs);
    auto alpha_loss = -(log_alpha * (logp.detach() + target_entropy)).mean();
    alpha_opt.zero_grad();
    alpha_loss.backward();
    alpha_opt.step();
    auto alpha = log_alpha.detach().exp();
    torch::Tensor y;
    {
      torch::NoGradGuard g;
      auto [a_next, logp_next] = actor->sample(nxt);
      auto sa_next = torch::cat({nxt, a_next}, 1);
      auto q_next = torch::min(q1_t->forward(sa_next), q2_t->forward(sa_next)) - alpha * logp_next;
      y = rew + 0.99 * (1 - done) * q_next;
    }
    auto sa = torch::cat({obs, act}, 1);
    auto critic_loss =
        0.5 * (torch::mse_loss(q1->forward(sa), y) + torch::mse_loss(q2->forward(sa), y));
    critic_opt.zero_grad();
    critic_loss.backward();
    critic_opt.step();
    for (auto& p : critic_params) p.requires_grad_(false);
    auto sa_pi = torch::cat({obs, a_pi}, 1);
    auto actor_loss = (alpha * logp - torch::min(q1->forward(sa_pi), q2->forward(sa_pi))).mean();
    actor_opt.zero_grad();
    actor_loss.backward();
    actor_opt.step();
    for (auto& p : critic_params) p.requires_grad_(true);
    torch::NoGradGuard g;
    for (size_t i = 0; i < critic_params.size(); ++i) {
      target_params[i].mul_(0.995).add_(critic_params[i], 0.005);
    }
  };
  for (int i = 0; i < 20; ++i) update();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < iterations; ++i) update();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  // Which BLAS, OpenMP and allocator libraries this process mapped: the ones that ran.
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> libs;
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const std::string base = path.substr(path.rfind('/') + 1);
    for (const char* k : {"blas", "lapack", "omp", "jemalloc", "dnnl", "mkl"}) {
      if (base.find(k) != std::string::npos) libs.insert(path);
    }
  }
  std::fprintf(stderr, "loaded:");
  for (const std::string& l : libs) std::fprintf(stderr, " %s", l.c_str());
  std::fprintf(stderr, "\n");
  std::printf("ms_per_update=%.3f\n", ms / iterations);
  return 0;
}
