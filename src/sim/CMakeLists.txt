touchtrack_add_library(sim SOURCES procedural_mug.cpp DEPS touchtrack::core)
