#pragma once
// The data lines of a generic CSV, parsed in parallel chunks (docs/formats.md "Speed").
#include <cstddef>
#include <filesystem>
#include <string_view>

#include "text_scan.hpp"

namespace inswb::detail {

/// Parses `body`, the text after the header line (line number `lines_before`), whose rows hold
/// `n_fields` fields split by `delimiter`, into `out.log` (which may already hold nothing else),
/// with the anomalies in file order. Long bodies with a time column are split at line boundaries
/// over up to `threads` threads; errors are those of a sequential pass, first in file order.
/// `copy` (MappedText::copier), when given, reads the body in pieces instead of through the mapping.
void parse_csv_body(const std::filesystem::path& path, std::string_view body, long lines_before, char delimiter,
                    std::size_t n_fields, const RowLayout& layout, const std::array<bool, kChannelCount>& present,
                    int threads, ReadResult& out, const TextCopy& copy = {});

}  // namespace inswb::detail
