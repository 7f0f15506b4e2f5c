// The replay buffer: FIFO with a fixed capacity, uniform sampling, terminated apart from
// truncated, save and load.
#include <doctest/doctest.h>

#include <set>

#include "rl/replay_buffer.hpp"

namespace mdpo::rl {
namespace {

void add_numbered(ReplayBuffer& b, int k, bool terminated = false, bool truncated = false) {
  const double obs[2] = {double(k), -double(k)}, next[2] = {k + 0.5, -k - 0.5};
  const float act[1] = {float(k) / 100};
  b.add(obs, act, 10.0 * k, next, terminated, truncated);
}

TEST_CASE("replay: stores transitions, overwrites the oldest when full") {
  ReplayBuffer b(4, 2, 1);
  for (int k = 0; k < 6; ++k) add_numbered(b, k, k == 2, k == 3);
  CHECK(b.size() == 4);
  nn::Rng rng(1);
  Batch<float> batch;
  std::set<int> seen;
  for (int i = 0; i < 50; ++i) {
    nn::Rng draws = rng;  // sample takes one draw per row, in the batch's order
    b.sample(rng, 8, false, batch);
    REQUIRE(batch.rows.size() == 8);
    for (Index r = 0; r < 8; ++r) {
      const int k = static_cast<int>(batch.obs(r, 0));
      seen.insert(k);
      CHECK(batch.rows[static_cast<std::size_t>(r)] == static_cast<Index>(draws.below(4)));
      CHECK(batch.rows[static_cast<std::size_t>(r)] == k % 4);  // k went into row k mod 4
      CHECK(batch.obs(r, 1) == -k);
      CHECK(batch.next_obs(r, 0) == k + 0.5f);  // the true next observation
      CHECK(batch.actions(r, 0) == doctest::Approx(k / 100.0));
      CHECK(batch.rewards(r) == 10.0f * k);
      CHECK(batch.terminated(r) == (k == 2 ? 1.f : 0.f));  // truncation is not terminal
    }
  }
  CHECK(seen == std::set<int>{2, 3, 4, 5});  // 0 and 1 were overwritten
  b.sample(rng, 64, /*timeout_terminal=*/true, batch);
  for (Index r = 0; r < 64; ++r) {
    const int k = static_cast<int>(batch.obs(r, 0));
    CHECK(batch.terminated(r) == (k == 2 || k == 3 ? 1.f : 0.f));
  }
}

TEST_CASE("replay: sampling is uniform and reproducible") {
  ReplayBuffer b(10, 2, 1);
  for (int k = 0; k < 10; ++k) add_numbered(b, k);
  nn::Rng r1(5), r2(5);
  Batch<float> x, y;
  int counts[10] = {};
  for (int i = 0; i < 2000; ++i) {
    b.sample(r1, 10, false, x);
    b.sample(r2, 10, false, y);
    REQUIRE(x.obs == y.obs);
    for (Index r = 0; r < 10; ++r) ++counts[static_cast<int>(x.obs(r, 0))];
  }
  for (int c : counts) CHECK(c == doctest::Approx(2000).epsilon(0.08));
}

TEST_CASE("replay: save and load restore the contents and the write position") {
  ReplayBuffer a(5, 2, 1), b(5, 2, 1);
  for (int k = 0; k < 7; ++k) add_numbered(a, k);
  nn::TensorArchive ar;
  a.save(ar, "replay");
  b.load(ar, "replay");
  add_numbered(a, 7);
  add_numbered(b, 7);
  nn::Rng r1(2), r2(2);
  Batch<float> x, y;
  a.sample(r1, 32, false, x);
  b.sample(r2, 32, false, y);
  CHECK(x.obs == y.obs);
  CHECK(x.rewards == y.rewards);
  ReplayBuffer small(3, 2, 1);
  CHECK_THROWS_AS(small.load(ar, "replay"), nn::FormatError);
  Batch<float> none;
  CHECK_THROWS_AS(ReplayBuffer(2, 2, 1).sample(r1, 1, false, none), std::logic_error);
}

}  // namespace
}  // namespace mdpo::rl
