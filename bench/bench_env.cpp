// Env steps per second of each task next to raw MuJoCo on the same model (ctrl, frame_skip x
// mj_step), so the env layer's cost reads as a ratio. Both run the same fixed random actions and
// reset every 1000 steps whatever the task's time limit; the env's episodes are not cut at
// termination, so both simulate the same kind of states.
#include <benchmark/benchmark.h>

#include <random>

#include "mujoco_env/mujoco_base.hpp"

namespace {

constexpr int kEpisode = 1000;

std::vector<double> actions(const mdpo::env::Env& e) {
  std::mt19937_64 rng(1);
  std::vector<double> a(static_cast<std::size_t>(kEpisode * e.act_dim()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = i % static_cast<std::size_t>(e.act_dim());
    a[i] = std::uniform_real_distribution<double>(e.action_low()[j], e.action_high()[j])(rng);
  }
  return a;
}

int frame_skip(const mdpo::env::Env& e, const mjModel* m) {
  return static_cast<int>(e.dt() / m->opt.timestep + 0.5);
}

void BM_Env(benchmark::State& state, const char* id) {
  auto env = mdpo::env::make_env(id);
  const std::vector<double> a = actions(*env);
  env->reset(0);
  int t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(env->step(a.data() + t * env->act_dim()));
    if (++t == kEpisode) {
      env->reset();
      t = 0;
    }
  }
  state.counters["steps/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RawMujoco(benchmark::State& state, const char* id) {
  auto env = mdpo::env::make_env(id);
  const std::vector<double> a = actions(*env);
  auto* base = dynamic_cast<mdpo::env::MujocoEnv*>(env.get());
  const mjModel* m = base->model();
  mjData* d = mj_makeData(m);
  const int skip = frame_skip(*env, m), nu = m->nu;
  mj_resetData(m, d);
  mj_forward(m, d);
  int t = 0;
  for (auto _ : state) {
    for (int i = 0; i < nu; ++i) d->ctrl[i] = a[static_cast<std::size_t>(t * nu + i)];
    for (int k = 0; k < skip; ++k) mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos[0]);
    if (++t == kEpisode) {
      mj_resetData(m, d);
      mj_forward(m, d);
      t = 0;
    }
  }
  mj_deleteData(d);
  state.counters["steps/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

// Every task, and Ant with its contact forces in the observation.
const std::vector<std::string>& ids() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> v = mdpo::env::env_ids();
    v.push_back("Ant-v4:use_contact_forces=true");
    return v;
  }();
  return all;
}

int register_all() {
  for (const std::string& s : ids()) {
    const char* id = s.c_str();
    benchmark::RegisterBenchmark((std::string("BM_Env/") + id).c_str(), BM_Env, id);
    benchmark::RegisterBenchmark((std::string("BM_RawMujoco/") + id).c_str(), BM_RawMujoco, id);
  }
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
