#pragma once
// A plain, direct overlapping Allan deviation (IEEE Std 952, eq. C.16 with full overlap), written
// naively on purpose: the tests use it to check the simulator's noise against theory.
#include <cstddef>
#include <vector>

namespace inswb::testsupport {

/// Overlapping ADEV of rate samples y at averaging factor m (τ = m·dt).
double overlapping_adev(const std::vector<double>& y, std::size_t m);

}  // namespace inswb::testsupport
