# engine: ESN models, readouts, classification, metrics, cross-validation, sweeps.
include(${PROJECT_SOURCE_DIR}/cmake/rcnavLibrary.cmake)
rcnav_add_library(engine
  PUBLIC_DEPS rcnav::kernels TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE_DEPS tomlplusplus::tomlplusplus fmt::fmt)
