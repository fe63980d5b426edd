// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace motif {

// Options of NormalizedCut(). Out-of-range values (groups < 0, max_groups < 1,
// kmeans_restarts < 1) are programmer errors (MOTIF_CHECK).
struct NcutOptions {
  int groups = 0;          // 0 = automatic by eigengap; > 0 = this many groups (clamped to n)
  int max_groups = 32;     // bound for the automatic choice
  std::uint64_t seed = 1;  // k-means++ seeding, deterministic
  int kmeans_restarts = 8;
};

struct NcutResult {
  std::vector<int> labels;  // one per item, 0..groups-1, numbered by first appearance
  int groups = 0;           // number of distinct labels
  // Smallest eigenvalues of the normalised Laplacian over the non-isolated items, ascending, in
  // [0, 2]: max(max_groups + 1, groups used for the embedding) of them, at most one per such item.
  std::vector<double> eigenvalues;

  bool operator==(const NcutResult&) const = default;
};

// Clusters n items given a symmetric non-negative similarity matrix W (n x n, diagonal ignored).
// Spectral embedding by the smallest eigenvectors of the normalised Laplacian
// I - D^-1/2 W D^-1/2, rows normalised to unit length (Ng-Jordan-Weiss), discretised by seeded
// k-means++ with restarts (best inertia).
// Group count: `groups` if > 0, else the largest eigengap among the first max_groups + 1
// Laplacian eigenvalues (ties: the larger count). Isolated items (zero degree) get a group each
// and are excluded from the embedding; a given `groups` counts them, so the other items get
// clamp(groups - isolated, 1, non-isolated) groups. Fewer groups result only when the embedding
// has fewer distinct points than requested (exact duplicates are never split).
// n = 0 gives an empty result, n = 1 one group. Deterministic for a given seed.
// W must be square, finite, non-negative and symmetric up to 1e-9 relative (MOTIF_CHECK).
// Connected components are solved separately: a dense eigensolver up to 400 items, Lanczos
// (Spectra) above for only the eigenpairs needed; 20k items with 30 non-zeros each take ~2 s.
// Gapless spectra (long chains of items) stop at an iteration budget with approximate pairs.
NcutResult NormalizedCut(const Eigen::MatrixXd& W, const NcutOptions& options);
// Same on a sparse matrix, which is what large instance graphs are. Explicit zeros are ignored.
NcutResult NormalizedCut(const Eigen::SparseMatrix<double>& W, const NcutOptions& options);

// Stable ids across re-clusterings: `old_ids[i]` is item i's previous group id (-1 = none) and
// `labels[i]` (>= 0) its new cluster label. Each new cluster inherits the old id it shares most
// items with (greedy over the (cluster, old id) pairs by descending overlap count, ties by
// smaller old id, then smaller label; each old id used at most once); remaining clusters get
// fresh ids *next_id, *next_id + 1, ... in order of first appearance, and *next_id is advanced.
// Every old id must be < *next_id so fresh ids never collide. Returns the new id per item.
// O(n log n).
std::vector<int> InheritIds(std::span<const int> old_ids, std::span<const int> labels,
                            int* next_id);

}  // namespace motif
