#include "rl/run_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mdpo::rl {

namespace fs = std::filesystem;

namespace {

// NaN and infinities are written as nan, inf and -inf, so that they can be found; an empty cell
// means "nothing to report" (no update or no episode in the window).
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// After entropy: the window's UpdateDiagnostics (rl/agent.hpp), q_abs_mean its mean per update,
// the others its extremes.
constexpr const char* kDiagnosticColumns =
    "q_abs_mean,q_abs_max,target_abs_max,log_std_min,log_std_max,log_term_abs_max,"
    "actor_grad_norm,critic_grad_norm,critic_loss_max,mu_abs_max";

}  // namespace

RunFiles::~RunFiles() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void RunFiles::lock() {
  if (lock_fd_ >= 0) return;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + dir_ + ": " + ec.message());
  const std::string file = path("lock");
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + file + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(fd, holder, sizeof holder - 1, 0);
    ::close(fd);
    if (err != EWOULDBLOCK) {
      throw std::runtime_error("cannot lock " + file + ": " + std::strerror(err));
    }
    std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw UsageError("--run-dir " + dir_ + ": in use by another mdpo process (pid " +
                     (pid.empty() ? "unknown" : pid) + "); one writer per run folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error("cannot write " + file + ": " + std::strerror(err));
  }
  lock_fd_ = fd;
}

void RunFiles::start(const std::string& config_json, const std::string& coef, int eval_episodes) {
  if (fs::exists(path("config.json"))) {
    throw UsageError("--run-dir " + dir_ + ": holds a run already (continue it with --resume)");
  }
  write_headers(config_json, coef, eval_episodes);
}

void RunFiles::restart(const std::string& config_json, const std::string& coef, int eval_episodes) {
  write_headers(config_json, coef, eval_episodes);
}

void RunFiles::write_headers(const std::string& config_json, const std::string& coef,
                             int eval_episodes) {
  nn::write_file_atomic(path("config.json"), config_json);
  nn::write_file_atomic(
      path("progress.csv"),
      "env_step,episodes,episode_return_mean,episode_return_last,episode_length_mean,"
      "updates,actor_loss,critic_loss," +
          coef + "," + coef + "_loss,entropy," + kDiagnosticColumns + ",steps_per_second,time_s\n");
  diagnostics_ = mu_column_ = true;
  std::string eval = "env_step,return_mean,return_std";
  for (int k = 0; k < eval_episodes; ++k) eval += ",return_" + std::to_string(k);
  nn::write_file_atomic(path("eval.csv"), eval + "\n");
}

void RunFiles::append(const std::string& file, const std::string& line) {
  std::ofstream out(path(file), std::ios::app);
  out << line;
  out.flush();
  if (!out) throw std::runtime_error("cannot append to " + path(file));
}

void RunFiles::append_progress(const ProgressRow& r) {
  const double e = static_cast<double>(r.win_episodes), u = static_cast<double>(r.updates);
  auto per_update = [&](double sum) { return r.updates ? num(sum / u) : std::string(); };
  std::ostringstream s;
  s << r.step << ',' << r.episodes << ',' << (r.win_episodes ? num(r.win_return_sum / e) : "")
    << ',' << (std::isnan(r.win_last_return) ? "" : num(r.win_last_return)) << ','
    << (r.win_episodes ? num(r.win_length_sum / e) : "") << ',' << r.updates << ','
    << per_update(r.metrics.actor_loss) << ',' << per_update(r.metrics.critic_loss) << ','
    << per_update(r.metrics.coef) << ',' << per_update(r.metrics.coef_loss) << ','
    << per_update(r.metrics.entropy);
  if (diagnostics_) {
    const UpdateDiagnostics& d = r.metrics.d;
    const bool any = r.diagnosed_updates > 0;
    auto cell = [&](double v) { return any ? num(v) : std::string(); };
    s << ',' << cell(d.q_abs_mean / static_cast<double>(r.diagnosed_updates)) << ','
      << cell(d.q_abs_max) << ',' << cell(d.target_abs_max) << ',' << cell(d.log_std_min) << ','
      << cell(d.log_std_max) << ',' << cell(d.log_term_abs_max) << ',' << cell(d.actor_grad_norm)
      << ',' << cell(d.critic_grad_norm) << ',' << cell(d.critic_loss_max);
    if (mu_column_) s << ',' << cell(d.mu_abs_max);
  }
  s << ',' << num(r.steps_per_second) << ',' << num(r.time_s) << '\n';
  append("progress.csv", s.str());
}

void RunFiles::append_eval(std::int64_t step, const std::vector<double>& returns) {
  double mean = 0, var = 0;
  for (double x : returns) mean += x;
  mean /= static_cast<double>(returns.size());
  for (double x : returns) var += (x - mean) * (x - mean);
  std::ostringstream s;
  s << step << ',' << num(mean) << ',' << num(std::sqrt(var / static_cast<double>(returns.size())));
  for (double x : returns) s << ',' << num(x);
  s << '\n';
  append("eval.csv", s.str());
}

void RunFiles::save_checkpoint(nn::TensorArchive& a) {
  a.put_int("files.progress_bytes", static_cast<std::int64_t>(fs::file_size(path("progress.csv"))));
  a.put_int("files.eval_bytes", static_cast<std::int64_t>(fs::file_size(path("eval.csv"))));
  a.save(path("checkpoint.bin"));
}

std::string RunFiles::video_path(const std::string& file) const {
  fs::create_directories(path("videos"));
  return path("videos/" + file);
}

void RunFiles::keep_checkpoint(std::int64_t step, std::int64_t keep) {
  const std::string kept = path("checkpoint-" + std::to_string(step) + ".bin");
  std::error_code ec;
  fs::remove(kept, ec);
  fs::create_hard_link(path("checkpoint.bin"), kept, ec);
  if (ec) fs::copy_file(path("checkpoint.bin"), kept, ec);  // a file system without links
  if (ec) throw std::runtime_error("cannot keep " + kept + ": " + ec.message());
  std::vector<std::pair<std::int64_t, fs::path>> all;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint-", 0) != 0 || name.size() < 16 ||
        name.compare(name.size() - 4, 4, ".bin") != 0) {
      continue;
    }
    const std::string digits = name.substr(11, name.size() - 15);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    all.emplace_back(std::stoll(digits), e.path());
  }
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep) < all.size(); ++i) {
    fs::remove(all[i].second, ec);
  }
}

bool RunFiles::has_checkpoint() const { return fs::exists(path("checkpoint.bin")); }

namespace {
constexpr std::pair<const char*, const char*> kCsvLengths[] = {
    {"progress.csv", "files.progress_bytes"}, {"eval.csv", "files.eval_bytes"}};
}  // namespace

nn::TensorArchive RunFiles::load_checkpoint() const {
  if (!has_checkpoint()) {
    throw UsageError("--resume: " + dir_ + " has no checkpoint.bin to continue from");
  }
  nn::TensorArchive a = nn::TensorArchive::load(path("checkpoint.bin"));
  for (auto [file, key] : kCsvLengths) {
    const std::int64_t bytes = a.get_int(key);
    if (bytes < 0) throw nn::FormatError(path("checkpoint.bin") + ": " + key + " is negative");
    if (!fs::exists(path(file)) || fs::file_size(path(file)) < static_cast<std::uintmax_t>(bytes)) {
      throw nn::FormatError(path(file) + ": shorter than when the checkpoint was written");
    }
  }
  return a;
}

void RunFiles::cut_to_checkpoint(const nn::TensorArchive& a) {
  // Rows written after the checkpoint are written again by the resumed run.
  for (auto [file, key] : kCsvLengths) {
    fs::resize_file(path(file), static_cast<std::uintmax_t>(a.get_int(key)));
  }
  std::ifstream in(path("progress.csv"));
  std::string header;
  std::getline(in, header);
  // A file keeps the columns its run started with: none before cd871ea, no mu_abs_max before
  // issue 31's last one.
  diagnostics_ = header.find(",q_abs_mean,") != std::string::npos;
  mu_column_ = header.find(",mu_abs_max,") != std::string::npos;
}

void RunFiles::save_policy(const nn::TensorArchive& a) { a.save(path("policy.bin")); }

void put_policy_meta(nn::TensorArchive& a, const TrainConfig& c, Index obs_dim, Index act_dim) {
  a.put_string("meta.env", c.env);
  a.put_string("meta.algo", name_of(c.algo));
  a.put_string("meta.hidden", hidden_text(c.hidden));
  a.put_string("meta.log_std_bound", name_of(c.log_std_bound));
  a.put_int("meta.obs_dim", obs_dim);
  a.put_int("meta.act_dim", act_dim);
  // Only where set, so that a run without it writes the files it always wrote.
  if (c.mean_bound > 0) a.put_string("meta.mean_bound", num(c.mean_bound));
  if (c.log_std_max != 2) a.put_string("meta.log_std_max", num(c.log_std_max));
  if (c.log_std_min != kClampLogStdMin) a.put_string("meta.log_std_min", num(c.log_std_min));
}

namespace {
// A number in (lo, hi] from meta entry `key` into `out`, if the archive has it.
void optional_meta_number(const nn::TensorArchive& a, const std::string& key, double lo, double hi,
                          double& out) {
  if (!a.contains(key)) return;
  const std::string b = a.get_string(key);
  char* end = nullptr;
  const double v = std::strtod(b.c_str(), &end);
  if (b.empty() || *end != '\0' || !(v > lo && v <= hi)) {
    throw nn::FormatError("policy: bad " + key + " '" + b + "'");
  }
  out = v;
}
}  // namespace

void read_policy_meta(const nn::TensorArchive& a, PolicyConfig& pc, std::string& env_id) {
  env_id = a.get_string("meta.env");
  const std::string algo = a.get_string("meta.algo");
  Algo known;
  if (!from_name(algo, known)) {
    throw nn::FormatError("policy: unknown algorithm '" + algo + "' in meta.algo");
  }
  const std::int64_t obs_dim = a.get_int("meta.obs_dim"), act_dim = a.get_int("meta.act_dim");
  if (obs_dim < 1 || obs_dim > 100000 || act_dim < 1 || act_dim > 100000) {
    throw nn::FormatError("policy: impossible sizes in meta (obs_dim " + std::to_string(obs_dim) +
                          ", act_dim " + std::to_string(act_dim) + ")");
  }
  const std::string bound = a.get_string("meta.log_std_bound");
  LogStdBound log_std_bound;
  if (!from_name(bound, log_std_bound)) {
    throw nn::FormatError("policy: unknown log-std bound '" + bound + "' in meta");
  }
  try {
    pc = PolicyConfig{obs_dim, act_dim, parse_hidden(a.get_string("meta.hidden")), log_std_bound};
  } catch (const UsageError& e) {
    throw nn::FormatError(std::string("policy: bad network settings in meta: ") + e.what());
  }
  // The trained policy's own bounds, written only where set (--mean-bound, --log-std-max,
  // --log-std-min).
  optional_meta_number(a, "meta.mean_bound", 0, 100, pc.mean_bound);
  optional_meta_number(a, "meta.log_std_max", kTanhLogStdMin, 2, pc.log_std_max);
  optional_meta_number(a, "meta.log_std_min", kClampLogStdMin, 2, pc.log_std_min);
  if (pc.log_std_min >= pc.log_std_max || !log_std_min_fits(pc.log_std_bound, pc.log_std_min)) {
    throw nn::FormatError("policy: meta.log_std_min " + num(pc.log_std_min) +
                          " does not fit its range (log_std_max " + num(pc.log_std_max) + ", " +
                          name_of(pc.log_std_bound) + ")");
  }
}

void check_policy_meta(const nn::TensorArchive& a, const TrainConfig& c, Index obs_dim,
                       Index act_dim) {
  nn::TensorArchive want;
  put_policy_meta(want, c, obs_dim, act_dim);
  for (const std::string& key : want.names()) {
    const bool same = want.shape(key).second == 1 && a.contains(key) &&
                      (key == "meta.obs_dim" || key == "meta.act_dim"
                           ? a.get_int(key) == want.get_int(key)
                           : a.get_string(key) == want.get_string(key));
    if (!same)
      throw nn::FormatError("checkpoint: " + key + " does not match the run's config.json");
  }
}

}  // namespace mdpo::rl
