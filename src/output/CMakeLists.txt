# What leaves the process: JSON lines and OSC (TUIO 2.0) through liblo (liblo-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
touchtrack_add_library(output SOURCES event_output.cpp json_lines.cpp
                       DEPS touchtrack::core touchtrack::scene touchtrack::interpret touchtrack::pipeline
                       PRIVATE_DEPS PkgConfig::LIBLO nlohmann_json::nlohmann_json)
