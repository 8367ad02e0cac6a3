#pragma once
// Private: a long series thinned to its envelope, for the page (hover reads every series at one
// x) and for the PNGs (llvmpipe rasterized every one of the demo's 20 000-sample noise segments
// of the six preprocessing figures; their envelope, 1 500 stretches across a plot under 1 000 px
// wide, draws the same pixels).
#include <cstddef>
#include <vector>

namespace inswb::report::detail {

/// The most points the page draws of one series: the demo's preprocessing channels have 360 000.
inline constexpr std::size_t kPageMaxPoints = 4000;

/// The indices a page keeps of `n` points of the series `ys` (NaN: a point not drawn), shared by
/// all of them so that a hover reads every series at one x: the first and last drawn point and,
/// in each of max_points / (2 · ys.size()) stretches of consecutive indices, each series' minimum
/// and maximum (its envelope). Ascending; all of 0..n-1 when n <= max_points.
std::vector<std::size_t> envelope_indices(std::size_t n, const std::vector<std::vector<double>>& ys,
                                          std::size_t max_points = kPageMaxPoints);

/// The PNGs' limit: four stretches per pixel column of an A4-wide figure at 150 dpi or less.
inline constexpr std::size_t kFigureMaxPoints = 3000;

}  // namespace inswb::report::detail
