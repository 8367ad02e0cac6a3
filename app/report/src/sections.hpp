#pragma once
// Private: the report's sections after the verdict page, each written once into a Document.
#include <nlohmann/json.hpp>

#include "document.hpp"

namespace inswb::report::detail {

void noise_section(Document& doc, const nlohmann::json& noise);
void calibration_section(Document& doc, const nlohmann::json& calibration, bool gyro);
void alignment_section(Document& doc, const nlohmann::json& alignment);
void history_section(Document& doc, const nlohmann::json& history);

}  // namespace inswb::report::detail
