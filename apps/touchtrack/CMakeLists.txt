add_executable(touchtrack main.cpp info_command.cpp params_command.cpp color_option.cpp generate_command.cpp simulate_command.cpp eval_command.cpp svg_plot.cpp detect_command.cpp track_command.cpp demo_command.cpp model_argument.cpp object_options.cpp preview.cpp zones_command.cpp eval_touch_command.cpp stop_signal.cpp scenarios.cpp record_command.cpp live_source.cpp live_viewer.cpp view_command.cpp)
target_link_libraries(touchtrack PRIVATE touchtrack::web touchtrack::output touchtrack::pipeline touchtrack::detect touchtrack::track touchtrack::eval touchtrack::io touchtrack::sim touchtrack::scene touchtrack::core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(touchtrack PRIVATE ${PROJECT_SOURCE_DIR}/apps)
# The web viewer's page and three.js (web/node_modules, npm ci at set-up); TOUCHTRACK_WEB_DIR overrides it at run time.
target_compile_definitions(touchtrack PRIVATE TOUCHTRACK_DATA_DIR="${TOUCHTRACK_DATA_DIR}" TOUCHTRACK_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
touchtrack_configure_target(touchtrack)
