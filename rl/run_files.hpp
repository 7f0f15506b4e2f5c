// The files of a run folder: config.json, progress.csv, eval.csv, checkpoint.bin, policy.bin.
// Every file but the two CSVs is written atomically; a checkpoint records the CSVs' lengths, so
// a resumed run cuts them back to the checkpoint and writes the same rows again.
#pragma once

#include <string>
#include <vector>

#include "nn/archive.hpp"
#include "rl/agent.hpp"
#include "rl/config.hpp"
#include "rl/env_state.hpp"

namespace mdpo::rl {

struct ProgressRow {
  std::int64_t step, episodes, win_episodes;
  double win_return_sum, win_length_sum, win_last_return;
  std::int64_t updates;
  UpdateMetrics metrics;  // sums over the window's updates; metrics.d as UpdateDiagnostics says
  std::int64_t diagnosed_updates;  // the updates metrics.d covers (all, but after a resume)
  double steps_per_second, time_s;
};

class RunFiles {
 public:
  explicit RunFiles(std::string dir) : dir_(std::move(dir)) {}
  ~RunFiles();
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;

  // Makes the folder if needed and takes its lock (flock on RUN/lock, holding this process's
  // pid) for the life of this object: a run folder has one writer. The kernel drops the lock
  // when the process dies, however it dies, so a killed run never leaves a stale one. A folder
  // whose lock another process holds is a UsageError naming the folder and the holder's pid.
  void lock();

  // A new run: creates the folder (refusing one that holds a run) and the files' headers.
  void start(const std::string& config_json, const std::string& coef_name, int eval_episodes);
  void append_progress(const ProgressRow& row);
  void append_eval(std::int64_t step, const std::vector<double>& returns);

  void save_checkpoint(nn::TensorArchive& archive);  // adds the CSV lengths
  bool has_checkpoint() const;
  // checkpoint.bin, just written at `step`, also as checkpoint-<step>.bin (a hard link: no
  // copy); of those, only the newest `keep` stay.
  void keep_checkpoint(std::int64_t step, std::int64_t keep);
  // Reads the checkpoint and checks that the CSVs are at least as long as it recorded; changes
  // nothing. cut_to_checkpoint then cuts them back to those lengths: call it only once the whole
  // checkpoint has loaded, so that a failed resume leaves every file as it was.
  nn::TensorArchive load_checkpoint() const;
  void cut_to_checkpoint(const nn::TensorArchive& archive);
  // Whether progress.csv has the diagnostic columns: a run started by an older binary keeps
  // its file's columns when a newer one resumes it.
  bool progress_has_diagnostics() const { return diagnostics_; }
  // A run stopped before its first checkpoint starts again: fresh CSV headers, a new config.json.
  void restart(const std::string& config_json, const std::string& coef_name, int eval_episodes);
  void save_policy(const nn::TensorArchive& archive);

  std::string path(const std::string& file) const { return dir_ + "/" + file; }
  // RUN/videos/<file>, the folder made if needed (--capture-video).
  std::string video_path(const std::string& file) const;

 private:
  void append(const std::string& file, const std::string& line);
  void write_headers(const std::string& config_json, const std::string& coef, int eval_episodes);
  std::string dir_;
  int lock_fd_ = -1;
  bool diagnostics_ = true;  // progress.csv has the diagnostic columns
  bool mu_column_ = true;    // ... and mu_abs_max among them
};

// The policy's sizes and settings, stored beside its parameters so `mdpo eval` can rebuild it.
void put_policy_meta(nn::TensorArchive& a, const TrainConfig& c, Index obs_dim, Index act_dim);
void read_policy_meta(const nn::TensorArchive& a, PolicyConfig& pc, std::string& env_id);
// FormatError unless a checkpoint's meta.* entries are those of this run (config and sizes).
void check_policy_meta(const nn::TensorArchive& a, const TrainConfig& c, Index obs_dim,
                       Index act_dim);

}  // namespace mdpo::rl
