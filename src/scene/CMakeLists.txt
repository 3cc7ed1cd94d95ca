touchtrack_add_library(scene
  SOURCES unproject.cpp output_space.cpp kd_tree.cpp normal_estimation.cpp
  DEPS touchtrack::core
  PRIVATE_DEPS nanoflann::nanoflann)
