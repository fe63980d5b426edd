// SPDX-License-Identifier: MIT
// Instance re-clustering of "Mining Motifs from Human Motion" (Meng, Yuan, Hans, Wu; Eurographics
// 2008), whose step 3 groups motif instances by normalized cut (Shi & Malik 2000). The spectral
// relaxation is discretised as in Ng, Jordan & Weiss (2001): unit-length rows + k-means.
#include "motif/cluster/normalized_cut.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Spectra/SymEigsSolver.h>

#include "motif/util/check.h"

namespace motif {
namespace {

using Index = Eigen::Index;
using Sparse = Eigen::SparseMatrix<double>;
using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Components up to this size get a full dense solve, exact whatever the spectrum. It grows as
// n^3 (~0.1 s at 400 items, ~5 s at 1500), while Lanczos for 33 pairs takes ~0.05 s at 1500.
constexpr Index kDenseLimit = 400;
constexpr int kMaxLloydIterations = 300;

bool NearlySymmetric(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

void CheckOptions(const NcutOptions& options) {
  MOTIF_CHECK(options.groups >= 0, "NcutOptions::groups must be >= 0");
  MOTIF_CHECK(options.max_groups >= 1, "NcutOptions::max_groups must be >= 1");
  MOTIF_CHECK(options.kmeans_restarts >= 1, "NcutOptions::kmeans_restarts must be >= 1");
}

// Both overloads reduce W to this: symmetric, off-diagonal, strictly positive entries only.
Sparse CleanDense(const Eigen::MatrixXd& w) {
  MOTIF_CHECK(w.rows() == w.cols(), "similarity matrix must be square");
  const Index n = w.rows();
  std::vector<Eigen::Triplet<double>> triplets;
  for (Index j = 0; j < n; ++j) {
    for (Index i = 0; i < n; ++i) {
      const double v = w(i, j);
      MOTIF_CHECK(std::isfinite(v) && v >= 0, "similarities must be finite and non-negative");
      if (i == j || v == 0) continue;
      MOTIF_CHECK(NearlySymmetric(v, w(j, i)), "similarity matrix must be symmetric");
      triplets.emplace_back(static_cast<int>(i), static_cast<int>(j), v);
    }
  }
  Sparse g(n, n);
  g.setFromTriplets(triplets.begin(), triplets.end());
  return g;
}

Sparse CleanSparse(const Sparse& w) {
  MOTIF_CHECK(w.rows() == w.cols(), "similarity matrix must be square");
  const Index n = w.rows();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(w.nonZeros()));
  for (Index j = 0; j < w.outerSize(); ++j) {
    for (Sparse::InnerIterator it(w, j); it; ++it) {
      const double v = it.value();
      MOTIF_CHECK(std::isfinite(v) && v >= 0, "similarities must be finite and non-negative");
      if (it.row() == j || v == 0) continue;
      triplets.emplace_back(static_cast<int>(it.row()), static_cast<int>(j), v);
    }
  }
  Sparse g(n, n);
  g.setFromTriplets(triplets.begin(), triplets.end());
  // Both are compressed with sorted inner indices, so a lockstep walk compares W with W^T.
  const Sparse t = g.transpose();
  for (Index j = 0; j < n; ++j) {
    Sparse::InnerIterator a(g, j);
    Sparse::InnerIterator b(t, j);
    for (; a && b; ++a, ++b) {
      MOTIF_CHECK(a.row() == b.row() && NearlySymmetric(a.value(), b.value()),
                  "similarity matrix must be symmetric");
    }
    MOTIF_CHECK(!a && !b, "similarity matrix must be symmetric");
  }
  return g;
}

// y = (D^-1/2 W D^-1/2 + I) x. The shift makes the operator positive semi-definite with the
// wanted eigenvalues (smallest of the Laplacian) at the top, near 2, so Spectra's relative
// tolerance acts like an absolute one there.
class ShiftedAffinityOp {
 public:
  using Scalar = double;
  explicit ShiftedAffinityOp(const RowSparse& affinity) : affinity_(affinity) {}
  Index rows() const { return affinity_.rows(); }
  Index cols() const { return affinity_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, affinity_.cols());
    Eigen::Map<Eigen::VectorXd> y(y_out, affinity_.rows());
    y.noalias() = affinity_ * x;  // row-major: a gather per row, cheaper than a column scatter
    y += x;
  }

 private:
  const RowSparse& affinity_;
};

// Smallest Laplacian eigenpairs of one connected component (at least one, ascending).
struct Spectrum {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;  // component size x values.size(), in the component's item order
};

Spectrum SolveDense(const Sparse& g, const std::vector<int>& items, const std::vector<int>& local,
                    const Eigen::VectorXd& inv_sqrt_degree, Index wanted) {
  const Index s = static_cast<Index>(items.size());
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Identity(s, s);
  for (Index a = 0; a < s; ++a) {
    const int i = items[a];
    for (Sparse::InnerIterator it(g, i); it; ++it) {
      laplacian(local[it.row()], a) -= it.value() * inv_sqrt_degree[i] * inv_sqrt_degree[it.row()];
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian);
  return {solver.eigenvalues().head(wanted), solver.eigenvectors().leftCols(wanted)};
}

// Reads the Ritz pairs of the final Lanczos factorization, converged or not: on a spectrum that
// is clustered without a gap (a long chain of items), the iteration budget runs out and the
// approximations are still the best embedding available.
class LanczosSolver : public Spectra::SymEigsSolver<ShiftedAffinityOp> {
 public:
  using Spectra::SymEigsSolver<ShiftedAffinityOp>::SymEigsSolver;

  // The `count` largest Ritz pairs, descending.
  Spectrum TopRitzPairs(Eigen::Index count) const {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> h(m_fac.matrix_H());
    Spectrum out;
    out.values = h.eigenvalues().tail(count).reverse();
    out.vectors = m_fac.matrix_V() * h.eigenvectors().rightCols(count).rowwise().reverse();
    return out;
  }
};

Spectrum SolveLanczos(const Sparse& g, const std::vector<int>& items, const std::vector<int>& local,
                      const Eigen::VectorXd& inv_sqrt_degree, Index wanted) {
  const Index s = static_cast<Index>(items.size());
  std::vector<Eigen::Triplet<double>> triplets;
  for (Index a = 0; a < s; ++a) {
    const int i = items[a];
    for (Sparse::InnerIterator it(g, i); it; ++it) {
      triplets.emplace_back(local[it.row()], static_cast<int>(a),
                            it.value() * inv_sqrt_degree[i] * inv_sqrt_degree[it.row()]);
    }
  }
  RowSparse affinity(s, s);
  affinity.setFromTriplets(triplets.begin(), triplets.end());
  ShiftedAffinityOp op(affinity);

  const Index nev = std::min(wanted, s - 1);
  // ncv >= 2 nev as Spectra advises, with slack for the clustered top of block-structured graphs.
  const Index ncv = std::min(s, std::max(2 * nev + 1, nev + 24));
  // Block-structured graphs converge in ~50 restarts; the budget (~ constant work across sizes)
  // only bites on gapless spectra, where approximate pairs are good enough.
  const Index max_restarts = std::clamp<Index>(2'000'000 / s, 100, 1000);
  LanczosSolver solver(op, nev, ncv);
  solver.init();  // fixed-seed start vector: deterministic
  solver.compute(Spectra::SortRule::LargestAlge, max_restarts, 1e-9,
                 Spectra::SortRule::LargestAlge);
  Spectrum out = solver.TopRitzPairs(nev);
  out.values = 2.0 - out.values.array();  // undo the shift: Laplacian eigenvalues, ascending
  return out;
}

// Deterministic across standard libraries: mt19937_64's output is specified, distributions are not.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double SquaredDistance(const double* a, const double* b, std::size_t dim) {
  double d = 0;
  for (std::size_t e = 0; e < dim; ++e) d += (a[e] - b[e]) * (a[e] - b[e]);
  return d;
}

struct Clustering {
  std::vector<std::size_t> assign;
  double inertia = std::numeric_limits<double>::infinity();
};

// One k-means++ seeding followed by Lloyd iterations on m points of `dim` doubles, row-major.
Clustering KMeansOnce(const std::vector<double>& x, std::size_t m, std::size_t dim, std::size_t k,
                      std::mt19937_64& rng) {
  const auto point = [&](std::size_t p) { return x.data() + p * dim; };
  std::vector<double> centers(k * dim, 0.0);
  const auto center = [&](std::size_t c) { return centers.data() + c * dim; };

  std::vector<double> d2(m, std::numeric_limits<double>::infinity());
  std::size_t live = 0;
  std::size_t next =
      std::min(m - 1, static_cast<std::size_t>(Uniform01(rng) * static_cast<double>(m)));
  while (true) {
    std::copy(point(next), point(next) + dim, center(live));
    ++live;
    double total = 0;
    for (std::size_t p = 0; p < m; ++p) {
      d2[p] = std::min(d2[p], SquaredDistance(point(p), center(live - 1), dim));
      total += d2[p];
    }
    // Stop early when every point sits on a centre: duplicates are never split.
    if (live == k || total <= 0) break;
    const double target = Uniform01(rng) * total;
    double cumulative = 0;
    for (std::size_t p = 0; p < m; ++p) {
      if (d2[p] <= 0) continue;
      next = p;  // the last positive one absorbs rounding at the top end
      cumulative += d2[p];
      if (cumulative > target) break;
    }
  }

  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  Clustering out;
  out.assign.assign(m, kNone);
  std::vector<double> sums(centers.size());
  std::vector<std::size_t> counts(live);
  std::vector<char> retired(live, 0);
  for (int iteration = 0; iteration < kMaxLloydIterations; ++iteration) {
    bool changed = false;
    for (std::size_t p = 0; p < m; ++p) {
      std::size_t best = kNone;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < live; ++c) {
        if (retired[c]) continue;
        const double d = SquaredDistance(point(p), center(c), dim);
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      changed = changed || out.assign[p] != best;
      out.assign[p] = best;
    }
    if (!changed) break;

    std::fill(sums.begin(), sums.end(), 0.0);
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t p = 0; p < m; ++p) {
      const std::size_t c = out.assign[p];
      ++counts[c];
      for (std::size_t e = 0; e < dim; ++e) sums[c * dim + e] += point(p)[e];
    }
    for (std::size_t c = 0; c < live; ++c) {
      if (counts[c] == 0) continue;
      for (std::size_t e = 0; e < dim; ++e) {
        center(c)[e] = sums[c * dim + e] / static_cast<double>(counts[c]);
      }
    }
    // An emptied cluster restarts at the point worst served by its centre; if every point is on
    // its centre there is nothing left to separate and the cluster is retired.
    for (std::size_t c = 0; c < live; ++c) {
      if (counts[c] != 0 || retired[c]) continue;
      std::size_t worst = kNone;
      double worst_d = 0;
      for (std::size_t p = 0; p < m; ++p) {
        const std::size_t owner = out.assign[p];
        if (counts[owner] < 2) continue;
        const double d = SquaredDistance(point(p), center(owner), dim);
        if (d > worst_d) {
          worst_d = d;
          worst = p;
        }
      }
      if (worst == kNone) {
        retired[c] = 1;
        continue;
      }
      std::copy(point(worst), point(worst) + dim, center(c));
      --counts[out.assign[worst]];
      counts[c] = 1;
      out.assign[worst] = c;
    }
  }
  out.inertia = 0;
  for (std::size_t p = 0; p < m; ++p) {
    out.inertia += SquaredDistance(point(p), center(out.assign[p]), dim);
  }
  return out;
}

// Connected components of the non-isolated items, each sorted, found by BFS from the smallest
// unvisited item so the order is deterministic. `local[i]` is item i's index in its component.
std::vector<std::vector<int>> Components(const Sparse& g, const std::vector<char>& isolated,
                                         std::vector<int>* local) {
  const int n = static_cast<int>(g.rows());
  std::vector<std::vector<int>> components;
  std::vector<char> seen(isolated);
  local->assign(isolated.size(), -1);
  for (int start = 0; start < n; ++start) {
    if (seen[start]) continue;
    std::vector<int> items{start};
    seen[start] = 1;
    for (std::size_t head = 0; head < items.size(); ++head) {
      for (Sparse::InnerIterator it(g, items[head]); it; ++it) {
        if (seen[it.row()]) continue;
        seen[it.row()] = 1;
        items.push_back(static_cast<int>(it.row()));
      }
    }
    std::sort(items.begin(), items.end());
    for (std::size_t a = 0; a < items.size(); ++a) (*local)[items[a]] = static_cast<int>(a);
    components.push_back(std::move(items));
  }
  return components;
}

NcutResult Cluster(const Sparse& g, const NcutOptions& options) {
  const int n = static_cast<int>(g.rows());
  NcutResult result;
  if (n == 0) return result;

  Eigen::VectorXd inv_sqrt_degree = Eigen::VectorXd::Zero(n);
  std::vector<char> isolated(n, 0);
  int isolated_count = 0;
  for (int i = 0; i < n; ++i) {
    double degree = 0;
    for (Sparse::InnerIterator it(g, i); it; ++it) degree += it.value();
    if (degree > 0) {
      inv_sqrt_degree[i] = 1.0 / std::sqrt(degree);
    } else {
      isolated[i] = 1;
      ++isolated_count;
    }
  }
  const int embedded = n - isolated_count;
  std::vector<int> local;
  const std::vector<std::vector<int>> components = Components(g, isolated, &local);

  int k = 1;
  std::vector<std::size_t> embedded_labels(embedded, 0);
  if (embedded > 0) {
    const int fixed =
        options.groups > 0 ? std::clamp(options.groups - isolated_count, 1, embedded) : 0;
    const int wanted = std::min(embedded, std::max(fixed, options.max_groups + 1));

    // The Laplacian is block diagonal over components: solve each, then merge the spectra.
    struct Pair {
      double value;
      int component;
      Index column;
    };
    std::vector<Spectrum> spectra;
    std::vector<Pair> pairs;
    for (std::size_t c = 0; c < components.size(); ++c) {
      const auto& items = components[c];
      const auto size = static_cast<Index>(items.size());
      const Index take = std::min<Index>(wanted, size);
      Spectrum sp = size <= kDenseLimit ? SolveDense(g, items, local, inv_sqrt_degree, take)
                                        : SolveLanczos(g, items, local, inv_sqrt_degree, take);
      // A connected component has exactly one zero eigenvalue; pin it so components tie exactly.
      sp.values[0] = 0;
      for (Index j = 0; j < sp.values.size(); ++j) {
        sp.values[j] = std::clamp(sp.values[j], 0.0, 2.0);
        pairs.push_back({sp.values[j], static_cast<int>(c), j});
      }
      spectra.push_back(std::move(sp));
    }
    // Ties (the zeros of several components) go to the larger component, so when components
    // must share groups the small ones are merged.
    std::sort(pairs.begin(), pairs.end(), [&](const Pair& a, const Pair& b) {
      if (a.value != b.value) return a.value < b.value;
      const std::size_t size_a = components[a.component].size();
      const std::size_t size_b = components[b.component].size();
      if (size_a != size_b) return size_a > size_b;
      if (a.component != b.component) return a.component < b.component;
      return a.column < b.column;
    });
    pairs.resize(std::min<std::size_t>(pairs.size(), wanted));
    for (const Pair& p : pairs) result.eigenvalues.push_back(p.value);

    if (fixed > 0) {
      k = std::min(fixed, static_cast<int>(pairs.size()));
    } else {
      // Largest gap lambda_{k+1} - lambda_k; ">=" prefers the larger k on ties, which matters
      // when more components than max_groups all pin eigenvalue 0.
      double best_gap = -1;
      for (std::size_t j = 1; j < pairs.size(); ++j) {
        const double gap = pairs[j].value - pairs[j - 1].value;
        if (gap >= best_gap) {
          best_gap = gap;
          k = static_cast<int>(j);
        }
      }
    }

    if (k > 1) {
      // One embedding row per non-isolated item, in item order. Items whose component got no
      // eigenvector (more components than groups) stay at the origin.
      const std::size_t dim = static_cast<std::size_t>(k);
      std::vector<int> row_of(n, -1);
      for (int i = 0, r = 0; i < n; ++i) {
        if (!isolated[i]) row_of[i] = r++;
      }
      std::vector<double> x(static_cast<std::size_t>(embedded) * dim, 0.0);
      for (std::size_t j = 0; j < dim; ++j) {
        const Pair& p = pairs[j];
        const auto& items = components[p.component];
        const Eigen::MatrixXd& vectors = spectra[p.component].vectors;
        for (std::size_t a = 0; a < items.size(); ++a) {
          x[row_of[items[a]] * dim + j] = vectors(static_cast<Index>(a), p.column);
        }
      }
      for (std::size_t r = 0; r < static_cast<std::size_t>(embedded); ++r) {
        double* row = x.data() + r * dim;
        const double norm = std::sqrt(std::inner_product(row, row + dim, row, 0.0));
        if (norm > 0) std::transform(row, row + dim, row, [norm](double v) { return v / norm; });
      }
      std::mt19937_64 rng(options.seed);
      Clustering best;
      for (int restart = 0; restart < options.kmeans_restarts; ++restart) {
        Clustering c = KMeansOnce(x, static_cast<std::size_t>(embedded), dim, dim, rng);
        if (c.inertia < best.inertia) best = std::move(c);
      }
      embedded_labels = std::move(best.assign);
    }
  }

  // Canonical numbering by first appearance; isolated items each get a group of their own.
  result.labels.resize(n);
  std::vector<int> canonical(k, -1);
  int next = 0;
  for (int i = 0, r = 0; i < n; ++i) {
    if (isolated[i]) {
      result.labels[i] = next++;
      continue;
    }
    int& c = canonical[embedded_labels[r++]];
    if (c < 0) c = next++;
    result.labels[i] = c;
  }
  result.groups = next;
  return result;
}

}  // namespace

NcutResult NormalizedCut(const Eigen::MatrixXd& W, const NcutOptions& options) {
  CheckOptions(options);
  return Cluster(CleanDense(W), options);
}

NcutResult NormalizedCut(const Eigen::SparseMatrix<double>& W, const NcutOptions& options) {
  CheckOptions(options);
  return Cluster(CleanSparse(W), options);
}

std::vector<int> InheritIds(std::span<const int> old_ids, std::span<const int> labels,
                            int* next_id) {
  MOTIF_CHECK(next_id != nullptr, "InheritIds needs next_id");
  MOTIF_CHECK(old_ids.size() == labels.size(), "InheritIds needs one old id per label");
  const std::size_t n = labels.size();

  // Clusters indexed by first appearance, which is also the order fresh ids are handed out in.
  std::unordered_map<int, int> cluster_of_label;
  std::vector<int> label_of_cluster;
  std::vector<int> cluster(n);
  for (std::size_t i = 0; i < n; ++i) {
    MOTIF_CHECK(labels[i] >= 0, "InheritIds labels must be >= 0");
    MOTIF_CHECK(old_ids[i] >= -1 && old_ids[i] < *next_id,
                "InheritIds old ids must be -1 or in [0, *next_id)");
    const auto [it, inserted] =
        cluster_of_label.emplace(labels[i], static_cast<int>(label_of_cluster.size()));
    if (inserted) label_of_cluster.push_back(labels[i]);
    cluster[i] = it->second;
  }

  std::vector<std::pair<int, int>> pairs;  // (cluster, old id)
  for (std::size_t i = 0; i < n; ++i) {
    if (old_ids[i] >= 0) pairs.emplace_back(cluster[i], old_ids[i]);
  }
  std::sort(pairs.begin(), pairs.end());
  struct Overlap {
    int count;
    int old_id;
    int cluster;
  };
  std::vector<Overlap> overlaps;
  for (std::size_t a = 0; a < pairs.size();) {
    std::size_t b = a;
    while (b < pairs.size() && pairs[b] == pairs[a]) ++b;
    overlaps.push_back({static_cast<int>(b - a), pairs[a].second, pairs[a].first});
    a = b;
  }
  std::sort(overlaps.begin(), overlaps.end(), [&](const Overlap& a, const Overlap& b) {
    if (a.count != b.count) return a.count > b.count;
    if (a.old_id != b.old_id) return a.old_id < b.old_id;
    return label_of_cluster[a.cluster] < label_of_cluster[b.cluster];
  });

  std::vector<int> id_of_cluster(label_of_cluster.size(), -1);
  std::unordered_set<int> used;
  for (const Overlap& o : overlaps) {
    int& id = id_of_cluster[o.cluster];
    if (id >= 0 || used.count(o.old_id) != 0) continue;
    id = o.old_id;
    used.insert(o.old_id);
  }
  for (int& id : id_of_cluster) {
    if (id < 0) id = (*next_id)++;
  }

  std::vector<int> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = id_of_cluster[cluster[i]];
  return ids;
}

}  // namespace motif
