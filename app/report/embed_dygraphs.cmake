# Writes OUT: dygraphs (Debian's libjs-dygraphs) as two byte arrays, so that report.html carries
# the library inline and the report module needs no file at run time.
file(READ "${JS}" js HEX)
file(READ "${CSS}" css HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," js "${js}")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," css "${css}")
file(WRITE "${OUT}.tmp" "// Generated from ${JS} and ${CSS} by app/report/embed_dygraphs.cmake.\n"
  "namespace inswb::report::detail {\n"
  "extern const char kDygraphJs[] = {${js} '\\0'};\n"
  "extern const char kDygraphCss[] = {${css} '\\0'};\n"
  "}  // namespace inswb::report::detail\n")
file(RENAME "${OUT}.tmp" "${OUT}")
