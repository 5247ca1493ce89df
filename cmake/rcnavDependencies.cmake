# Every dependency is a Debian package installed by scripts/setup.sh.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_LIST_DIR}/modules)
find_package(Eigen3 3.4 REQUIRED CONFIG)          # dense linear algebra, sparse storage
find_package(OpenMP REQUIRED)                     # threads inside one large kernel
find_package(TBB REQUIRED CONFIG)                 # many independent tasks (sweeps, rollouts)
find_package(fmt REQUIRED CONFIG)                 # formatting of messages and reports
find_package(nlohmann_json 3 REQUIRED CONFIG)     # results.json, model specs readable from Python
find_package(tomlplusplus REQUIRED CONFIG)        # config files
find_package(BLAS REQUIRED)                       # OpenBLAS: batched GEMM and Gram products (BLAS::BLAS)
find_package(CHOLMOD REQUIRED)                    # sparse Cholesky (cmake/modules/FindCHOLMOD.cmake)

# Spectra (header only): Arnoldi eigen-solver for the spectral radius of large reservoirs.
find_path(SPECTRA_INCLUDE_DIR Spectra/GenEigsSolver.h REQUIRED)

if(NOT RCNAV_ENGINE_ONLY)
  find_package(CLI11 REQUIRED CONFIG)             # command line of the rcnav executable
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)  # e-puck physics
endif()
if(RCNAV_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
endif()
if(RCNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
