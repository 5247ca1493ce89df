# engine: ESN models, readouts, classification, metrics, cross-validation, sweeps.
# Public headers need only kernels (Eigen, OpenMP, TBB): toml++, fmt and nlohmann-json are used
# by the sources alone (nlohmann-json is header-only, so it is not even a link dependency).
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(engine
  PUBLIC_DEPS rcnav::kernels TBB::tbb
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> tomlplusplus::tomlplusplus fmt::fmt)
