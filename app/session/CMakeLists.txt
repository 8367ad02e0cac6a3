# The session wing (docs/sessions.md): a session's stages run in order with their rules
# (fingerprints, blocking, all-or-nothing stages, one run per folder), the manifest, the unit's
# history store and the JUnit file. It runs command lines through a StageRunner that app/ gives it
# (the in-process CLI), so it links no command and parses no YAML.
add_library(inswb_session
  src/fingerprint.cpp
  src/folder.cpp
  src/history.cpp
  src/history_sqlite.cpp
  src/history_postgres.cpp
  src/pg_connection.cpp
  src/history_schema.cpp
  src/history_location.cpp
  src/recorder.cpp
  src/junit.cpp
  src/manifest.cpp
  src/run.cpp
  src/stage.cpp)
add_library(inswb::session ALIAS inswb_session)
target_include_directories(inswb_session PUBLIC include)
target_link_libraries(inswb_session PUBLIC inswb::results PRIVATE SQLite::SQLite3 PkgConfig::inswb_libpq inswb_warnings)
