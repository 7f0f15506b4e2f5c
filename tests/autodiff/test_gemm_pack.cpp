// The products' operand packing (gemm_pack.hpp) against layouts written out element by element
// here: every tile edge (sizes around 16 and 32), odd inner sizes, leading dimensions larger than
// the rows, and nothing written outside the output. Bit for bit.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "autodiff/gemm_pack.hpp"

namespace mdpo::ad {
namespace {

using MatF = Matrix<float>;

const std::vector<Index> kSizes = {1, 2, 5, 15, 16, 17, 23, 31, 32, 33, 47, 64};

// A stored operand with a leading dimension 3 larger than its rows (a column block of a larger
// matrix, as linear_pair passes them).
struct Stored {
  MatF x;
  Index rows, cols, ld;
  Stored(Index r, Index c) : x(MatF::Random(r + 3, c)), rows(r), cols(c), ld(r + 3) {}
  float operator()(Index i, Index j) const { return x(i, j); }
  const float* data() const { return x.data(); }
};

// Element (r, c) of op(X) for X stored plain or transposed.
float op_at(const Stored& s, bool t, Index r, Index c) { return t ? s(c, r) : s(r, c); }

std::uint32_t bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// Round to nearest even, written independently of detail::bf16_bits.
std::uint16_t bf16_of(float x) {
  const std::uint32_t u = bits(x), lsb = (u >> 16) & 1u;
  return static_cast<std::uint16_t>((u + 0x7fffu + lsb) >> 16);
}

constexpr std::uint32_t kSentinel = 0xdeadbeefu;

TEST_CASE("transpose: every tile edge and leading dimension, bit for bit, nothing else written") {
  for (Index rows : kSizes) {
    for (Index cols : kSizes) {
      INFO(rows, " x ", cols);
      const Stored in(rows, cols);
      const Index ldo = cols + 2;
      std::vector<float> out(static_cast<std::size_t>(ldo * rows));
      std::fill(out.begin(), out.end(), -7.f);
      detail::transpose(out.data(), ldo, in.data(), in.ld, rows, cols);
      bool same = true, untouched = true;
      for (Index i = 0; i < rows; ++i) {
        for (Index j = 0; j < ldo; ++j) {
          const float got = out[static_cast<std::size_t>(i * ldo + j)];
          if (j < cols) same = same && bits(got) == bits(in(i, j));
          if (j >= cols) untouched = untouched && got == -7.f;
        }
      }
      CHECK(same);
      CHECK(untouched);
    }
  }
}

TEST_CASE("bf16 operands: A in VNNI words and B in columns, plain and transposed, odd k padded") {
  for (bool t : {false, true}) {
    for (Index outer : kSizes) {
      for (Index k : kSizes) {
        INFO((t ? "transposed " : "plain "), outer, " x ", k);
        const Index k2 = k + (k & 1);
        // A: m = outer; stored m x k, or k x m if transposed.
        const Stored a = t ? Stored(k, outer) : Stored(outer, k);
        std::vector<std::uint32_t> vnni(static_cast<std::size_t>(outer * k2 / 2 + 4), kSentinel);
        detail::bf16_vnni(vnni.data(), a.data(), a.ld, t, outer, k);
        bool a_same = true;
        for (Index p = 0; p < k2 / 2; ++p) {
          for (Index i = 0; i < outer; ++i) {
            const std::uint32_t lo = bf16_of(op_at(a, t, i, 2 * p));
            const std::uint32_t hi = 2 * p + 1 < k ? bf16_of(op_at(a, t, i, 2 * p + 1)) : 0u;
            a_same = a_same && vnni[static_cast<std::size_t>(p * outer + i)] == (lo | hi << 16);
          }
        }
        CHECK(a_same);
        CHECK(vnni[static_cast<std::size_t>(outer * k2 / 2)] == kSentinel);
        // B: n = outer; stored k x n, or n x k if transposed.
        const Stored b = t ? Stored(outer, k) : Stored(k, outer);
        std::vector<std::uint16_t> cols(static_cast<std::size_t>(k2 * outer + 4), 0xbeef);
        detail::bf16_columns(cols.data(), b.data(), b.ld, t, k, outer);
        bool b_same = true;
        for (Index j = 0; j < outer; ++j) {
          for (Index kk = 0; kk < k2; ++kk) {
            const std::uint16_t want = kk < k ? bf16_of(op_at(b, t, kk, j)) : 0;
            b_same = b_same && cols[static_cast<std::size_t>(j * k2 + kk)] == want;
          }
        }
        CHECK(b_same);
        CHECK(cols[static_cast<std::size_t>(k2 * outer)] == 0xbeef);
      }
    }
  }
}

TEST_CASE("bf16 rounding: nearest even at the halfway points, as the products' inputs") {
  // 1 + 2^-8 is halfway between 1 and 1 + 2^-7: even is 1. 1 + 3 2^-8 is halfway between
  // 1 + 2^-7 and 1 + 2^-6: even is 1 + 2^-6.
  CHECK(detail::bf16_bits(1.f + 0x1p-8f) == bf16_of(1.f));
  CHECK(detail::bf16_bits(1.f + 3 * 0x1p-8f) == bf16_of(1.f + 0x1p-6f));
  CHECK(detail::bf16_bits(-2.5f) == 0xc020);
  // The packing rounds the same way (one column of 32 halfway values, plain and transposed).
  Stored x(32, 1);
  for (Index i = 0; i < 32; ++i) x.x(i, 0) = 1.f + static_cast<float>(2 * i + 1) * 0x1p-8f;
  std::vector<std::uint16_t> cols(32);
  detail::bf16_columns(cols.data(), x.data(), x.ld, false, 32, 1);
  bool same = true;
  for (Index i = 0; i < 32; ++i)
    same = same && cols[static_cast<std::size_t>(i)] == bf16_of(x(i, 0));
  CHECK(same);
}

}  // namespace
}  // namespace mdpo::ad
