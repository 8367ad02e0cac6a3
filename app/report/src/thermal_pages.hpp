#pragma once
// Private: the thermal calibration's pages (docs/report.md "Thermal calibration"), from
// thermal_calibration.json alone: each parameter against temperature with the plateaus, the fit
// and its band; the residual at each plateau; the held-out check; the ramp method's bias change,
// hysteresis and gradient.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "chart.hpp"
#include "document.hpp"
#include "figures.hpp"

namespace inswb::report::detail {

/// InputError naming the file and the key when thermal_calibration.json is not of the shape the
/// pages read (checked before anything is rendered).
void check_thermal(const nlohmann::json& thermal, const std::filesystem::path& file);

/// The thermal figures into `dir`, appended to `out`: sections "thermal:SENSOR" (a plateau fit)
/// and "thermal_ramp:SENSOR" (a ramp), SENSOR as the file names the triad.
void thermal_figures(const nlohmann::json& thermal, ChartRenderer& renderer, const std::filesystem::path& dir,
                     std::vector<Figure>& out);

/// The thermal pages: per triad its plateaus, parameters, figures, residuals and held-out check,
/// then per ramp its table and figure.
void thermal_section(Document& pdf, const nlohmann::json& thermal, const std::vector<Figure>& figures);

}  // namespace inswb::report::detail
