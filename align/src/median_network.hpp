#pragma once
// Private: the running median of the outlier rule for windows of up to kMaxNetworkWindow samples,
// eight centres at a time.
#include <cstddef>

namespace inswb::align::detail {

inline constexpr std::size_t kMaxNetworkWindow = 31;

/// dev[k] = |y[k] − median(y[k−h … k+h])|, h = window / 2, window odd ≤ kMaxNetworkWindow, for k
/// from `begin` in steps of eight while k + 8 ≤ end (every window inside y). Returns the first k
/// not done: the caller finishes the last few.
std::size_t median_deviation_network(const double* y, std::size_t window, std::size_t begin, std::size_t end,
                                     double* dev);

}  // namespace inswb::align::detail
