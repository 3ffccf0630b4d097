// A strength-2 covering array by the greedy AETG construction (Cohen et al. 1997):
// each new row starts from the level that is in the most uncovered pairs, then fixes
// the other features one by one (in a random order) to the level that covers the most
// new pairs with the features already fixed; the best of several candidate rows is
// kept. Deterministic (a fixed seed).
#include <algorithm>
#include <numeric>

#include "tools/sweep/cases.hpp"

namespace glp::cases {

std::vector<std::vector<int>> pairwiseRows(const std::vector<int>& counts) {
  const size_t nf = counts.size();
  // covered[a][b][la * counts[b] + lb] for a < b
  std::vector<std::vector<std::vector<char>>> covered(nf, std::vector<std::vector<char>>(nf));
  size_t uncovered = 0;
  for (size_t a = 0; a < nf; ++a)
    for (size_t b = a + 1; b < nf; ++b) {
      covered[a][b].assign(size_t(counts[a]) * size_t(counts[b]), 0);
      uncovered += covered[a][b].size();
    }
  auto isCovered = [&](size_t a, int la, size_t b, int lb) {
    if (a > b) std::swap(a, b), std::swap(la, lb);
    return covered[a][b][size_t(la) * size_t(counts[b]) + size_t(lb)] != 0;
  };

  std::vector<std::vector<int>> rows;
  if (nf == 0) return rows;
  if (nf == 1) {
    for (int l = 0; l < counts[0]; ++l) rows.push_back({l});
    return rows;
  }
  Rng rng(0x5EED);
  constexpr int kCandidates = 24;
  while (uncovered > 0) {
    // The (feature, level) in the most uncovered pairs starts every candidate.
    size_t f0 = 0;
    int l0 = 0;
    size_t most = 0;
    for (size_t a = 0; a < nf; ++a)
      for (int la = 0; la < counts[a]; ++la) {
        size_t m = 0;
        for (size_t b = 0; b < nf; ++b)
          if (b != a)
            for (int lb = 0; lb < counts[b]; ++lb) m += !isCovered(a, la, b, lb);
        if (m > most) most = m, f0 = a, l0 = la;
      }
    std::vector<int> best;
    size_t best_gain = 0;
    for (int c = 0; c < kCandidates; ++c) {
      std::vector<size_t> order;
      for (size_t a = 0; a < nf; ++a)
        if (a != f0) order.push_back(a);
      for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
      std::vector<int> row(nf, -1);
      row[f0] = l0;
      std::vector<size_t> fixed{f0};
      size_t gain = 0;
      for (size_t a : order) {
        int pick = 0;
        size_t pick_gain = 0;
        bool first = true;
        const int start = int(rng.below(size_t(counts[a])));  // break ties fairly
        for (int k = 0; k < counts[a]; ++k) {
          const int la = (start + k) % counts[a];
          size_t g = 0;
          for (size_t b : fixed) g += !isCovered(a, la, b, row[b]);
          if (first || g > pick_gain) pick = la, pick_gain = g, first = false;
        }
        row[a] = pick;
        gain += pick_gain;
        fixed.push_back(a);
      }
      if (best.empty() || gain > best_gain) best = row, best_gain = gain;
    }
    for (size_t a = 0; a < nf; ++a)
      for (size_t b = a + 1; b < nf; ++b) {
        char& cell = covered[a][b][size_t(best[a]) * size_t(counts[b]) + size_t(best[b])];
        if (!cell) cell = 1, --uncovered;
      }
    rows.push_back(std::move(best));
  }
  return rows;
}

}  // namespace glp::cases
