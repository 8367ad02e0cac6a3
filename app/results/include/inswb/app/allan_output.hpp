#pragma once
// the files and the console text of `inswb allan` (DESIGN "noise.json", docs/allan.md).
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

#include <inswb/calib/characterize.hpp>

namespace inswb::app {

nlohmann::json noise_json(const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec);
/// tau_s, then <axis>_adev,<axis>_lo,<axis>_hi for every axis.
std::string allan_csv(const calib::AllanResult& r);
/// Kalibr's imu.yaml: continuous-time densities, the largest of the three axes of each triad.
std::string kalibr_yaml(const calib::AllanResult& r);
void print_summary(std::ostream& out, const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec);

}  // namespace inswb::app
