// SPDX-License-Identifier: MIT
// Dynamic time warping between an occurrence and its motif's exemplar: the alignment that the
// motif sets of DESIGN.md measure occurrences along (tempo 0.5x-2x maps frame to frame).
#include "motif/motif/alignment.h"

#include <algorithm>
#include <limits>

#include "motif/motion/features.h"

namespace motif {
namespace {

int Samples(int length, int max_samples) { return std::max(1, std::min(length, max_samples)); }

// Row of sample s of n over a segment of `length` rows: evenly spaced, first and last included.
int SampleRow(int s, int n, int length) {
  if (n <= 1) return 0;
  return static_cast<int>((static_cast<std::int64_t>(s) * (length - 1) + (n - 1) / 2) / (n - 1));
}

}  // namespace

Alignment AlignSegments(const SegmentView& a, const SegmentView& ref, std::span<const float> weights_sq,
                        const AlignOptions& options, std::vector<float>* scratch) {
  Alignment out;
  if (a.length <= 0 || ref.length <= 0) {
    out.mean = std::numeric_limits<float>::infinity();
    out.ref_end = 0;
    return out;
  }
  const int n = Samples(a.length, options.max_samples);
  const int m = Samples(ref.length, options.max_samples);
  scratch->resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(m));
  float* acc = scratch->data();
  // Symmetric step weights (diagonal 2, sideways 1): every path to (i, j) weighs i + j + 2, so
  // the accumulated cost divided by that is the mean distance along the path.
  for (int i = 0; i < n; ++i) {
    const float* x = a.Row(SampleRow(i, n, a.length));
    float* row = acc + static_cast<std::size_t>(i) * static_cast<std::size_t>(m);
    const float* up = row - m;
    for (int j = 0; j < m; ++j) {
      const float d = PoseDistance(x, ref.Row(SampleRow(j, m, ref.length)), weights_sq);
      float best;
      if (i == 0 && j == 0) {
        best = 2 * d;
      } else if (i == 0) {
        best = row[j - 1] + d;
      } else if (j == 0) {
        best = up[j] + d;
      } else {
        best = std::min({up[j] + d, row[j - 1] + d, up[j - 1] + 2 * d});
      }
      row[j] = best;
    }
  }
  const float* last = acc + static_cast<std::size_t>(n - 1) * static_cast<std::size_t>(m);
  if (!options.open_end) {
    out.mean = last[m - 1] / static_cast<float>(n + m);
    return out;
  }
  // A repetition cut short aligns to a prefix of the exemplar, but to at least a third of it.
  float best = std::numeric_limits<float>::infinity();
  int best_j = m - 1;
  for (int j = std::max(0, (m - 1) / 3); j < m; ++j) {
    const float v = last[j] / static_cast<float>(n + j + 1);
    if (v < best) {
      best = v;
      best_j = j;
    }
  }
  out.mean = best;
  out.ref_end = m > 1 ? static_cast<float>(best_j) / static_cast<float>(m - 1) : 1.0f;
  return out;
}

}  // namespace motif
