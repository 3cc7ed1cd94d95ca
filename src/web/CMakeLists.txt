# The web viewer's server (issue 8): cpp-httplib (libcpp-httplib-dev: a shared library, its
# pkg-config flags select the build's TLS/compression layout), server-sent events, JSON.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
touchtrack_add_library(web SOURCES viewer_server.cpp viewer_messages.cpp
                       DEPS touchtrack::core touchtrack::scene touchtrack::pipeline
                       PRIVATE_DEPS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
