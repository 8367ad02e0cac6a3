#pragma once
// gyro_calibration.json (DESIGN) and the console summary in °/h, ppm and arcsec.
#include <inswb/calib/gyro_calibration.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace inswb::app {

nlohmann::json gyro_table_json(const calib::GyroCalibration& g, const std::vector<calib::GyroRun>& runs,
                               const std::vector<std::string>& logs, const calib::GyroTableOptions& o, bool counts);
void print_gyro_model(std::ostream& out, const TriadModel& model,
                      const Eigen::Matrix<double, calib::kGyroParams, 1>& sigma, bool counts);
void print_gyro_summary(std::ostream& out, const calib::GyroCalibration& g, const std::vector<calib::GyroRun>& runs,
                        bool counts);

}  // namespace inswb::app
