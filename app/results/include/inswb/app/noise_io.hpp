#pragma once
// noise.json (DESIGN "noise.json") read back into the figures the alignment uses.
#include <inswb/align/model.hpp>
#include <string>

namespace inswb::app {

/// Per triad, the RMS over its axes of the fitted white noise and bias instability; a term the
/// Allan analysis could not resolve enters through its upper bound (conservative). InputError
/// naming the file for anything but an inswb noise.json of schema 1.
align::MeasuredNoise load_noise_file(const std::string& path);

}  // namespace inswb::app
