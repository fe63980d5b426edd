// SPDX-License-Identifier: MIT
#include "motif/cluster/normalized_cut.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "motif/util/check.h"

namespace motif {
namespace {

struct Planted {
  Eigen::MatrixXd w;
  std::vector<int> truth;  // block per item
  int blocks = 0;
};

// Blocks of random sizes in [min_size, max_size], items shuffled so blocks are not contiguous.
// Within a block every pair is similar (uniform [0.5, 1]); across blocks a pair is linked with
// probability `noise_p` at weight uniform (0, 0.05].
Planted MakePlanted(std::uint64_t seed, int blocks, int min_size, int max_size,
                    double noise_p = 0.2) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> size(min_size, max_size);
  std::uniform_real_distribution<double> strong(0.5, 1.0);
  std::uniform_real_distribution<double> weak(1e-3, 0.05);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  Planted p;
  p.blocks = blocks;
  for (int b = 0; b < blocks; ++b) p.truth.insert(p.truth.end(), size(rng), b);
  std::shuffle(p.truth.begin(), p.truth.end(), rng);
  const auto n = static_cast<Eigen::Index>(p.truth.size());
  p.w = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      double v = 0;
      if (p.truth[i] == p.truth[j]) {
        v = strong(rng);
      } else if (coin(rng) < noise_p) {
        v = weak(rng);
      }
      p.w(i, j) = p.w(j, i) = v;
    }
  }
  return p;
}

// Independent reference for "same partition up to renaming": adjusted Rand index from the
// contingency table (Hubert & Arabie 1985). 1 exactly when the partitions agree.
double AdjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b) {
  EXPECT_EQ(a.size(), b.size());
  std::map<std::pair<int, int>, double> table;
  std::map<int, double> rows, cols;
  for (std::size_t i = 0; i < a.size(); ++i) {
    table[{a[i], b[i]}] += 1;
    rows[a[i]] += 1;
    cols[b[i]] += 1;
  }
  const auto pairs = [](double x) { return x * (x - 1) / 2; };
  double index = 0, sum_rows = 0, sum_cols = 0;
  for (const auto& [key, count] : table) index += pairs(count);
  for (const auto& [key, count] : rows) sum_rows += pairs(count);
  for (const auto& [key, count] : cols) sum_cols += pairs(count);
  const double expected = sum_rows * sum_cols / pairs(static_cast<double>(a.size()));
  const double maximum = (sum_rows + sum_cols) / 2;
  if (maximum == expected) return 1.0;  // both partitions trivial
  return (index - expected) / (maximum - expected);
}

// Labels are 0..groups-1 and numbered by first appearance.
void ExpectCanonical(const NcutResult& r) {
  int next = 0;
  for (int label : r.labels) {
    ASSERT_GE(label, 0);
    ASSERT_LE(label, next);
    if (label == next) ++next;
  }
  EXPECT_EQ(next, r.groups);
}

Eigen::SparseMatrix<double> ToSparse(const Eigen::MatrixXd& w) { return w.sparseView(); }

// ---------------------------------------------------------------------------------------------
// Planted partitions, swept over seeds.

class NcutPlantedTest : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(NcutPlantedTest, AutomaticGroupCountRecoversBlocks) {
  const std::uint64_t seed = GetParam();
  const int blocks = 3 + static_cast<int>(seed % 4);  // 3..6
  const Planted p = MakePlanted(seed, blocks, 5, 60);
  const NcutResult r = NormalizedCut(p.w, {});
  ExpectCanonical(r);
  EXPECT_EQ(r.groups, blocks);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, r.labels), 1.0);
  // The eigengap that chose the count: `blocks` small eigenvalues, then a jump.
  ASSERT_EQ(r.eigenvalues.size(), std::min<std::size_t>(33, p.truth.size()));
  EXPECT_TRUE(std::is_sorted(r.eigenvalues.begin(), r.eigenvalues.end()));
  EXPECT_EQ(r.eigenvalues.front(), 0.0);
  EXPECT_LT(r.eigenvalues[blocks - 1], 0.2);
  EXPECT_GT(r.eigenvalues[blocks], 0.8);
}

TEST_P(NcutPlantedTest, GivenGroupCountRecoversBlocks) {
  const std::uint64_t seed = GetParam() + 1000;
  const int blocks = 3 + static_cast<int>(seed % 4);
  const Planted p = MakePlanted(seed, blocks, 5, 60);
  NcutOptions options;
  options.groups = blocks;
  options.max_groups = 2;  // must not bound a given count
  const NcutResult r = NormalizedCut(p.w, options);
  ExpectCanonical(r);
  EXPECT_EQ(r.groups, blocks);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, r.labels), 1.0);
}

TEST_P(NcutPlantedTest, SparseOverloadMatchesDense) {
  const Planted p = MakePlanted(GetParam() + 2000, 4, 5, 60, 0.05);
  const NcutResult dense = NormalizedCut(p.w, {});
  const NcutResult sparse = NormalizedCut(ToSparse(p.w), {});
  EXPECT_EQ(dense.labels, sparse.labels);
  EXPECT_EQ(dense.groups, sparse.groups);
  ASSERT_EQ(dense.eigenvalues.size(), sparse.eigenvalues.size());
  for (std::size_t j = 0; j < dense.eigenvalues.size(); ++j) {
    EXPECT_NEAR(dense.eigenvalues[j], sparse.eigenvalues[j], 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(NcutSeeds, NcutPlantedTest, ::testing::Range<std::uint64_t>(1, 13));

TEST(NormalizedCutTest, MaxGroupsBoundsTheAutomaticCount) {
  const Planted p = MakePlanted(77, 6, 20, 30);
  NcutOptions options;
  options.max_groups = 3;
  const NcutResult r = NormalizedCut(p.w, options);
  EXPECT_LE(r.groups, 3);
  EXPECT_EQ(r.eigenvalues.size(), 4u);
  // Coarser, but never cuts a block.
  std::map<int, int> label_of_block;
  for (std::size_t i = 0; i < p.truth.size(); ++i) {
    const auto [it, inserted] = label_of_block.emplace(p.truth[i], r.labels[i]);
    EXPECT_EQ(it->second, r.labels[i]) << "block " << p.truth[i] << " was split";
  }
}

TEST(NormalizedCutTest, DisconnectedBlocksAreComponents) {
  // No noise at all: the Laplacian has one exact zero per block.
  const Planted p = MakePlanted(5, 5, 5, 40, 0.0);
  const NcutResult r = NormalizedCut(p.w, {});
  EXPECT_EQ(r.groups, 5);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, r.labels), 1.0);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(r.eigenvalues[j], 0.0);
  EXPECT_GT(r.eigenvalues[5], 0.5);
}

TEST(NormalizedCutTest, MoreComponentsThanMaxGroupsMergesWholeComponents) {
  const Planted p = MakePlanted(9, 8, 5, 10, 0.0);
  NcutOptions options;
  options.max_groups = 4;
  const NcutResult r = NormalizedCut(p.w, options);
  EXPECT_EQ(r.groups, 4);
  std::map<int, int> label_of_block;
  for (std::size_t i = 0; i < p.truth.size(); ++i) {
    const auto [it, inserted] = label_of_block.emplace(p.truth[i], r.labels[i]);
    EXPECT_EQ(it->second, r.labels[i]) << "component " << p.truth[i] << " was split";
  }
}

TEST(NormalizedCutTest, DuplicateItemsStayTogether) {
  // Items of a block are exact duplicates (identical rows of W), blocks weakly linked.
  const std::vector<int> sizes{7, 3, 12, 4};
  const double between[4][4] = {
      {1, 0.02, 0, 0.01}, {0.02, 1, 0.03, 0}, {0, 0.03, 1, 0.02}, {0.01, 0, 0.02, 1}};
  std::vector<int> truth;
  for (int b = 0; b < 4; ++b) truth.insert(truth.end(), sizes[b], b);
  std::mt19937_64 rng(3);
  std::shuffle(truth.begin(), truth.end(), rng);
  const auto n = static_cast<Eigen::Index>(truth.size());
  Eigen::MatrixXd w(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      w(i, j) = between[truth[i]][truth[j]];
    }
  }
  const NcutResult r = NormalizedCut(w, {});
  EXPECT_EQ(r.groups, 4);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(truth, r.labels), 1.0);
}

TEST(NormalizedCutTest, DiagonalIsIgnored) {
  Planted p = MakePlanted(21, 4, 5, 30);
  const NcutResult plain = NormalizedCut(p.w, {});
  p.w.diagonal().setConstant(1e3);
  EXPECT_EQ(NormalizedCut(p.w, {}), plain);
  EXPECT_EQ(NormalizedCut(ToSparse(p.w), {}), plain);
}

// ---------------------------------------------------------------------------------------------
// Large sparse graphs: the Lanczos (Spectra) path.

struct SparsePlanted {
  Eigen::SparseMatrix<double> w;
  std::vector<int> truth;
};

// `blocks` blocks of random sizes summing to n; each item links to `degree` random members of its
// block (weight [0.5, 1]) and to `noise` random items of other blocks (weight (0, 0.05]).
SparsePlanted MakeSparsePlanted(std::uint64_t seed, int n, int blocks, int degree, int noise) {
  std::mt19937_64 rng(seed);
  std::vector<int> cuts;
  std::uniform_int_distribution<int> cut(1, n - 1);
  while (static_cast<int>(cuts.size()) < blocks - 1) {
    const int c = cut(rng);
    // Blocks of at least n / (4 blocks) items keep the eigengap clear.
    bool ok = true;
    for (int other : cuts) ok = ok && std::abs(other - c) >= n / (4 * blocks);
    ok = ok && c >= n / (4 * blocks) && n - c >= n / (4 * blocks);
    if (ok) cuts.push_back(c);
  }
  cuts.push_back(0);
  cuts.push_back(n);
  std::sort(cuts.begin(), cuts.end());
  SparsePlanted p;
  std::vector<std::vector<int>> members(blocks);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  p.truth.resize(n);
  for (int b = 0; b < blocks; ++b) {
    for (int r = cuts[b]; r < cuts[b + 1]; ++r) {
      const int item = order[r];
      p.truth[item] = b;
      members[b].push_back(item);
    }
  }
  std::uniform_real_distribution<double> strong(0.5, 1.0);
  std::uniform_real_distribution<double> weak(1e-3, 0.05);
  std::uniform_int_distribution<int> any(0, n - 1);
  std::map<std::pair<int, int>, double> edges;
  const auto link = [&](int i, int j, double v) {
    if (i == j) return;
    edges[{std::min(i, j), std::max(i, j)}] = v;
  };
  for (int i = 0; i < n; ++i) {
    const auto& mine = members[p.truth[i]];
    std::uniform_int_distribution<std::size_t> pick(0, mine.size() - 1);
    for (int d = 0; d < degree; ++d) link(i, mine[pick(rng)], strong(rng));
    for (int d = 0; d < noise; ++d) {
      const int j = any(rng);
      if (p.truth[j] != p.truth[i]) link(i, j, weak(rng));
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (const auto& [key, v] : edges) {
    triplets.emplace_back(key.first, key.second, v);
    triplets.emplace_back(key.second, key.first, v);
  }
  p.w.resize(n, n);
  p.w.setFromTriplets(triplets.begin(), triplets.end());
  return p;
}

TEST(NormalizedCutSparseTest, LargeGraphRecoversBlocks) {
  const SparsePlanted p = MakeSparsePlanted(42, 3000, 8, 12, 2);
  const auto start = std::chrono::steady_clock::now();
  const NcutResult r = NormalizedCut(p.w, {});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("seconds", std::to_string(seconds));
  ExpectCanonical(r);
  EXPECT_EQ(r.groups, 8);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, r.labels), 1.0);
  ASSERT_EQ(r.eigenvalues.size(), 33u);
  EXPECT_TRUE(std::is_sorted(r.eigenvalues.begin(), r.eigenvalues.end()));
  EXPECT_LT(r.eigenvalues[7], 0.1);
  EXPECT_GT(r.eigenvalues[8], 0.3);
}

TEST(NormalizedCutSparseTest, LargeGraphWithGivenGroups) {
  const SparsePlanted p = MakeSparsePlanted(7, 900, 5, 10, 3);
  NcutOptions options;
  options.groups = 5;
  const NcutResult r = NormalizedCut(p.w, options);
  EXPECT_EQ(r.groups, 5);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, r.labels), 1.0);
}

// Circulant graph on items [first, first + n): i linked to i +- s (mod n) for s in `offsets`,
// weight 1. Its normalised Laplacian has the closed-form spectrum
// 1 - (1/|S|) sum_s cos(2 pi j s / n), j = 0..n-1, where j and n - j coincide: repeated
// eigenvalues, the hard case for a single-vector Lanczos run.
std::vector<double> AddCirculant(int first, int n, const std::vector<int>& offsets,
                                 std::vector<Eigen::Triplet<double>>* triplets) {
  for (int i = 0; i < n; ++i) {
    for (int s : offsets) {
      triplets->emplace_back(first + i, first + (i + s) % n, 1.0);
      triplets->emplace_back(first + (i + s) % n, first + i, 1.0);
    }
  }
  std::vector<double> spectrum;
  for (int j = 0; j < n; ++j) {
    double sum = 0;
    for (int s : offsets) sum += std::cos(2 * std::numbers::pi * j * s / n);
    spectrum.push_back(std::max(0.0, 1 - sum / static_cast<double>(offsets.size())));
  }
  return spectrum;
}

TEST(NormalizedCutSparseTest, LanczosMatchesClosedFormSpectrum) {
  // Two components above the dense limit, each with doubly repeated eigenvalues.
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> expected = AddCirculant(0, 450, {1, 5, 23, 97, 180}, &triplets);
  const std::vector<double> second = AddCirculant(450, 500, {1, 5, 23, 97, 180}, &triplets);
  expected.insert(expected.end(), second.begin(), second.end());
  std::sort(expected.begin(), expected.end());
  Eigen::SparseMatrix<double> w(950, 950);
  w.setFromTriplets(triplets.begin(), triplets.end());
  const NcutResult r = NormalizedCut(w, {});
  ASSERT_EQ(r.eigenvalues.size(), 33u);
  for (std::size_t j = 0; j < 33; ++j) EXPECT_NEAR(r.eigenvalues[j], expected[j], 1e-7) << j;
  EXPECT_EQ(r.groups, 2);
  for (int i = 0; i < 950; ++i) EXPECT_EQ(r.labels[i], i < 450 ? 0 : 1);
}

TEST(NormalizedCutSparseTest, LanczosOnGaplessChain) {
  // A path: normalised Laplacian eigenvalues 1 - cos(pi j / (n - 1)), clustered near 0 with no
  // gap, the slowest case for Lanczos. Still within budget at this size, so exact.
  const int n = 1000;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i + 1 < n; ++i) {
    triplets.emplace_back(i, i + 1, 1.0);
    triplets.emplace_back(i + 1, i, 1.0);
  }
  Eigen::SparseMatrix<double> w(n, n);
  w.setFromTriplets(triplets.begin(), triplets.end());
  const NcutResult r = NormalizedCut(w, {});
  ASSERT_EQ(r.eigenvalues.size(), 33u);
  for (std::size_t j = 0; j < 33; ++j) {
    EXPECT_NEAR(r.eigenvalues[j], 1 - std::cos(std::numbers::pi * static_cast<double>(j) / (n - 1)),
                1e-8)
        << j;
  }
  // Growing gaps: the count lands on max_groups, and groups are contiguous runs of the chain.
  EXPECT_EQ(r.groups, 32);
  int runs = 1;
  for (int i = 1; i < n; ++i) runs += r.labels[i] != r.labels[i - 1];
  EXPECT_EQ(runs, 32);
}

// ---------------------------------------------------------------------------------------------
// Regimes: isolated items, tiny n, all-zero W, determinism.

TEST(NormalizedCutTest, IsolatedItemsGetTheirOwnGroups) {
  const Planted p = MakePlanted(13, 3, 10, 20);
  const auto m = static_cast<Eigen::Index>(p.truth.size());
  // Insert isolated items at positions 0, 5 and the end.
  const std::vector<Eigen::Index> isolated{0, 5, m + 2};
  const Eigen::Index n = m + 3;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  std::vector<Eigen::Index> where;
  std::vector<int> truth;
  for (Eigen::Index i = 0, src = 0; i < n; ++i) {
    if (std::find(isolated.begin(), isolated.end(), i) != isolated.end()) {
      truth.push_back(100 + static_cast<int>(i));
    } else {
      where.push_back(i);
      truth.push_back(p.truth[src++]);
    }
  }
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < m; ++b) {
      w(where[a], where[b]) = p.w(a, b);
    }
  }
  w(5, 5) = 1.0;  // a self-similarity alone does not connect an item
  const NcutResult r = NormalizedCut(w, {});
  ExpectCanonical(r);
  EXPECT_EQ(r.groups, 6);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(truth, r.labels), 1.0);
  EXPECT_EQ(r.labels[0], 0);
  EXPECT_EQ(r.eigenvalues.size(), std::min<std::size_t>(33, m));

  // A given count includes the isolated items.
  NcutOptions options;
  options.groups = 6;
  EXPECT_EQ(NormalizedCut(w, options).labels, r.labels);
  options.groups = 2;  // fewer than isolated + 1: the connected items form one group
  const NcutResult coarse = NormalizedCut(w, options);
  EXPECT_EQ(coarse.groups, 4);
}

TEST(NormalizedCutTest, AllZeroSimilarityGivesSingletons) {
  const NcutResult r = NormalizedCut(Eigen::MatrixXd::Zero(5, 5), {});
  EXPECT_EQ(r.groups, 5);
  EXPECT_EQ(r.labels, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(r.eigenvalues.empty());
  const NcutResult s = NormalizedCut(Eigen::SparseMatrix<double>(5, 5), {});
  EXPECT_EQ(s, r);
}

TEST(NormalizedCutTest, TinyInputs) {
  EXPECT_EQ(NormalizedCut(Eigen::MatrixXd(0, 0), {}), NcutResult{});
  EXPECT_EQ(NormalizedCut(Eigen::SparseMatrix<double>(0, 0), {}), NcutResult{});

  const NcutResult one = NormalizedCut(Eigen::MatrixXd::Zero(1, 1), {});
  EXPECT_EQ(one.labels, std::vector<int>{0});
  EXPECT_EQ(one.groups, 1);
  NcutOptions three;
  three.groups = 3;
  EXPECT_EQ(NormalizedCut(Eigen::MatrixXd::Ones(1, 1), three).groups, 1);  // clamped to n

  Eigen::MatrixXd pair(2, 2);
  pair << 0, 0.3, 0.3, 0;
  const NcutResult joined = NormalizedCut(pair, {});
  EXPECT_EQ(joined.labels, (std::vector<int>{0, 0}));
  EXPECT_EQ(joined.groups, 1);
  ASSERT_EQ(joined.eigenvalues.size(), 2u);  // a single edge: Laplacian spectrum {0, 2}
  EXPECT_EQ(joined.eigenvalues[0], 0.0);
  EXPECT_NEAR(joined.eigenvalues[1], 2.0, 1e-12);
  NcutOptions two;
  two.groups = 2;
  EXPECT_EQ(NormalizedCut(pair, two).labels, (std::vector<int>{0, 1}));
  EXPECT_EQ(NormalizedCut(Eigen::MatrixXd::Zero(2, 2), {}).labels, (std::vector<int>{0, 1}));
}

TEST(NormalizedCutTest, SameSeedSameResult) {
  // Ambiguous input (uniform random similarities) so k-means seeding actually matters.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd w(80, 80);
  for (Eigen::Index i = 0; i < 80; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) w(i, j) = w(j, i) = u(rng);
  }
  NcutOptions options;
  options.groups = 5;
  options.seed = 1234;
  const NcutResult a = NormalizedCut(w, options);
  const NcutResult b = NormalizedCut(w, options);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.groups, 5);
  ExpectCanonical(a);
  const SparsePlanted big = MakeSparsePlanted(5, 800, 4, 8, 2);
  EXPECT_EQ(NormalizedCut(big.w, {}), NormalizedCut(big.w, {}));
}

TEST(NormalizedCutTest, HeavyNoiseStillRecovered) {
  // Nine in ten cross-block pairs carry noise (up to 0.05), small blocks.
  const Planted p = MakePlanted(31, 6, 5, 12, 0.9);
  const NcutResult automatic = NormalizedCut(p.w, {});
  EXPECT_EQ(automatic.groups, 6);
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, automatic.labels), 1.0);
  NcutOptions options;
  options.groups = 6;
  options.kmeans_restarts = 1;
  EXPECT_DOUBLE_EQ(AdjustedRandIndex(p.truth, NormalizedCut(p.w, options).labels), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Programmer errors reach MOTIF_CHECK; a throwing handler turns them into testable exceptions.

struct CheckError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class NormalizedCutCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SetCheckHandler([](const char*, int, const char*, const char* msg) { throw CheckError(msg); });
  }
  void TearDown() override { SetCheckHandler(nullptr); }
};

TEST_F(NormalizedCutCheckTest, RejectsNonSquare) {
  EXPECT_THROW(NormalizedCut(Eigen::MatrixXd::Zero(2, 3), {}), CheckError);
  EXPECT_THROW(NormalizedCut(Eigen::SparseMatrix<double>(3, 2), {}), CheckError);
}

TEST_F(NormalizedCutCheckTest, RejectsAsymmetric) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(3, 3);
  w(0, 1) = 0.5;
  EXPECT_THROW(NormalizedCut(w, {}), CheckError);
  EXPECT_THROW(NormalizedCut(ToSparse(w), {}), CheckError);
  w(1, 0) = 0.4;
  EXPECT_THROW(NormalizedCut(w, {}), CheckError);
  EXPECT_THROW(NormalizedCut(ToSparse(w), {}), CheckError);
  w(1, 0) = 0.5 * (1 + 1e-12);  // rounding-level asymmetry is accepted
  EXPECT_NO_THROW(NormalizedCut(w, {}));
  EXPECT_NO_THROW(NormalizedCut(ToSparse(w), {}));
}

TEST_F(NormalizedCutCheckTest, RejectsNegativeAndNonFinite) {
  for (double bad :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Eigen::MatrixXd w = Eigen::MatrixXd::Ones(3, 3);
    w(2, 1) = w(1, 2) = bad;
    EXPECT_THROW(NormalizedCut(w, {}), CheckError) << bad;
    EXPECT_THROW(NormalizedCut(ToSparse(w), {}), CheckError) << bad;
  }
}

TEST_F(NormalizedCutCheckTest, RejectsBadOptions) {
  const Eigen::MatrixXd w = Eigen::MatrixXd::Ones(3, 3);
  NcutOptions groups;
  groups.groups = -1;
  EXPECT_THROW(NormalizedCut(w, groups), CheckError);
  NcutOptions max_groups;
  max_groups.max_groups = 0;
  EXPECT_THROW(NormalizedCut(w, max_groups), CheckError);
  NcutOptions restarts;
  restarts.kmeans_restarts = 0;
  EXPECT_THROW(NormalizedCut(w, restarts), CheckError);
}

TEST_F(NormalizedCutCheckTest, InheritIdsRejectsBadArguments) {
  int next = 5;
  const std::vector<int> two{0, 0};
  const std::vector<int> one{0};
  EXPECT_THROW(InheritIds(two, one, &next), CheckError);
  EXPECT_THROW(InheritIds(two, two, nullptr), CheckError);
  EXPECT_THROW(InheritIds(std::vector<int>{5}, one, &next), CheckError);  // old id >= next_id
  EXPECT_THROW(InheritIds(std::vector<int>{-2}, one, &next), CheckError);
  EXPECT_THROW(InheritIds(one, std::vector<int>{-1}, &next), CheckError);  // negative label
}

// ---------------------------------------------------------------------------------------------
// Stable ids.

TEST(InheritIdsTest, UnchangedDataKeepsEveryId) {
  const Planted p = MakePlanted(17, 5, 5, 60);
  const NcutResult first = NormalizedCut(p.w, {});
  int next_id = 40;
  const std::vector<int> none(first.labels.size(), -1);
  const std::vector<int> ids = InheritIds(none, first.labels, &next_id);
  EXPECT_EQ(next_id, 40 + first.groups);

  // Same data, another seed and the items in another order: the labels are a different
  // permutation, but every item keeps its id and no fresh id is spent.
  std::vector<int> perm(first.labels.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 rng(4);
  std::shuffle(perm.begin(), perm.end(), rng);
  const auto n = static_cast<Eigen::Index>(perm.size());
  Eigen::MatrixXd shuffled(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      shuffled(i, j) = p.w(perm[i], perm[j]);
    }
  }
  NcutOptions options;
  options.seed = 8;
  const NcutResult second = NormalizedCut(shuffled, options);
  std::vector<int> old_ids(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i) old_ids[i] = ids[perm[i]];
  EXPECT_NE(second.labels, first.labels);  // the renaming is not trivial
  EXPECT_EQ(InheritIds(old_ids, second.labels, &next_id), old_ids);
  EXPECT_EQ(next_id, 40 + first.groups);

  // And fed straight back without changes.
  EXPECT_EQ(InheritIds(ids, NormalizedCut(p.w, {}).labels, &next_id), ids);
  EXPECT_EQ(next_id, 40 + first.groups);
}

TEST(InheritIdsTest, SplitKeepsIdOnLargerPart) {
  // Old group 7 (20 items) splits 8 / 12; the larger part comes second in label order.
  std::vector<int> old_ids(20, 7), labels;
  labels.insert(labels.end(), 8, 0);
  labels.insert(labels.end(), 12, 1);
  int next_id = 10;
  const std::vector<int> ids = InheritIds(old_ids, labels, &next_id);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(ids[i], 10);
  for (int i = 8; i < 20; ++i) EXPECT_EQ(ids[i], 7);
  EXPECT_EQ(next_id, 11);
}

TEST(InheritIdsTest, MergeKeepsIdWithMoreItems) {
  std::vector<int> old_ids, labels(14, 3);
  old_ids.insert(old_ids.end(), 5, 2);
  old_ids.insert(old_ids.end(), 9, 4);
  int next_id = 6;
  EXPECT_EQ(InheritIds(old_ids, labels, &next_id), std::vector<int>(14, 4));
  EXPECT_EQ(next_id, 6);
}

TEST(InheritIdsTest, TiesGoToSmallerOldId) {
  const std::vector<int> old_ids{3, 3, 1, 1};
  const std::vector<int> labels{0, 0, 0, 0};
  int next_id = 4;
  EXPECT_EQ(InheritIds(old_ids, labels, &next_id), std::vector<int>(4, 1));
}

TEST(InheritIdsTest, EachOldIdIsUsedOnce) {
  // Old id 0 dominates both new clusters; the bigger overlap wins it, the other cluster falls back
  // to its next overlap (old id 1), and the third cluster, overlapping only id 0, gets a fresh id.
  const std::vector<int> old_ids{0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  const std::vector<int> labels{0, 0, 0, 0, 1, 1, 1, 1, 2, 2};
  int next_id = 2;
  const std::vector<int> ids = InheritIds(old_ids, labels, &next_id);
  EXPECT_EQ(ids, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 2, 2}));
  EXPECT_EQ(next_id, 3);
}

TEST(InheritIdsTest, FreshIdsAdvanceNextIdInOrderOfAppearance) {
  const std::vector<int> old_ids{-1, 5, -1, 5, -1, -1};
  const std::vector<int> labels{9, 4, 2, 4, 9, 2};  // labels need not be canonical
  int next_id = 6;
  EXPECT_EQ(InheritIds(old_ids, labels, &next_id), (std::vector<int>{6, 5, 7, 5, 6, 7}));
  EXPECT_EQ(next_id, 8);
  EXPECT_TRUE(InheritIds({}, {}, &next_id).empty());
  EXPECT_EQ(next_id, 8);
}

}  // namespace
}  // namespace motif
