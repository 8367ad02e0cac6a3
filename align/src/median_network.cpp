#include "median_network.hpp"

#include <cstring>
#include <inswb/devices/vector_clones.hpp>

namespace inswb::align::detail {
namespace {

typedef double Lanes __attribute__((vector_size(64)));  // eight centres side by side

}  // namespace

// Row i of the network holds sample k − h + i of the eight windows centred on k … k+7: one
// unaligned load of y. An odd-even transposition sort of the rows (n rounds sort n keys:
// Habermann 1972; Knuth, TAOCP vol. 3, §5.3.4) leaves every window's median in row h, with no
// branch on the data and no state carried from one centre to the next, where a sliding sorted
// window mispredicts on noise and chains each step on the last.
INSWB_VECTOR_CLONES
std::size_t median_deviation_network(const double* y, std::size_t window, std::size_t begin, std::size_t end,
                                     double* dev) {
  const std::size_t h = window / 2;
  Lanes rows[kMaxNetworkWindow];
  std::size_t k = begin;
  for (; k + 8 <= end; k += 8) {
    for (std::size_t i = 0; i < window; ++i) std::memcpy(&rows[i], y + k - h + i, sizeof(Lanes));
    for (std::size_t round = 0; round < window; ++round) {
      for (std::size_t i = round & 1; i + 1 < window; i += 2) {
        const Lanes a = rows[i], b = rows[i + 1];
        const auto less = a < b;
        rows[i] = less ? a : b;
        rows[i + 1] = less ? b : a;
      }
    }
    Lanes centre;
    std::memcpy(&centre, y + k, sizeof(Lanes));
    Lanes d = centre - rows[h];
    d = d < 0.0 ? -d : d;
    d += 0.0;  // −0 becomes +0, as std::abs gives it
    std::memcpy(dev + k, &d, sizeof(Lanes));
  }
  return k;
}

}  // namespace inswb::align::detail
