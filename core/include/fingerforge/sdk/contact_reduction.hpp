// Keeping a few points of a contact patch, as the engines that must do so all do it (C++17,
// header-only, for engine plugins). Staircase box parts pressed together report dozens of
// nearly coincident points per pair of bodies; a direct solver's cost grows with the cube of
// their number and degenerates on near-duplicates, while the corners and edge midpoints of the
// patch hold the object just as well.
#pragma once
#include <cstddef>
#include <limits>
#include <vector>

namespace ff {

/// Greedy farthest-point selection among n candidates: the deepest first, then repeatedly the
/// one farthest from every point kept, until k are kept or all the rest coincide with kept
/// ones. `depth(i)` is candidate i's penetration, `distance2(i, j)` a squared distance between
/// candidates; ties go to the lower index. `picked` receives the indices in the order chosen;
/// `scratch` is the caller's, so that a step allocates nothing once it has grown.
template <class Depth, class Distance2>
void pick_spread_points(std::size_t n, std::size_t k, Depth depth, Distance2 distance2, std::vector<double>& scratch,
                        std::vector<std::size_t>& picked) {
  picked.clear();
  if (n == 0 || k == 0) return;
  std::size_t next = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (depth(i) > depth(next)) next = i;
  scratch.assign(n, std::numeric_limits<double>::infinity());  // distance to the nearest kept point
  while (true) {
    picked.push_back(next);
    scratch[next] = -1;  // kept
    if (picked.size() >= k) return;
    std::size_t far = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (scratch[i] < 0) continue;
      const double d = distance2(i, next);
      if (d < scratch[i]) scratch[i] = d;
      if (far == n || scratch[i] > scratch[far]) far = i;
    }
    if (far == n || scratch[far] <= 0) return;
    next = far;
  }
}

}  // namespace ff
