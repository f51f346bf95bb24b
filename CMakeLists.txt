cmake_minimum_required(VERSION 3.18)
project(rall VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RALL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RALL_BUILD_BENCH "Build the Google Benchmark binary" ON)
option(RALL_BUILD_PYTHON "Build the rall_metrics Python module (pybind11)" ON)

option(RALL_FUZZ "Build only the torch-free libraries and the libFuzzer targets (clang)" OFF)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
if(RALL_FUZZ)
  # tests/fuzz/README.md: clang, ASan + UBSan on every torch-free library, libFuzzer targets.
  set(RALL_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Reference data")
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
  add_library(rall_warnings INTERFACE)
  target_compile_options(rall_warnings INTERFACE -Wall -Wextra)
  add_subdirectory(core/base)
  add_subdirectory(metrics)
  add_subdirectory(core)
  add_subdirectory(datasets)
  add_subdirectory(tests/fuzz)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Torch REQUIRED)  # here, so its imported targets are visible in every folder
# oneDNN directly (Debian libdnnl-dev, the same libdnnl.so.2 LibTorch runs on): the U-Net kernel
# of core/nn/onednn_unet.hpp.
find_package(dnnl 2.6 CONFIG REQUIRED)

# Warnings for the project's own code only; imported targets are SYSTEM includes.
add_library(rall_warnings INTERFACE)
target_compile_options(rall_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Where the read-only reference data lives; tests and defaults read it from here.
set(RALL_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Reference data folder")
get_filename_component(RALL_SHARED_DATA_DIR "${RALL_SHARED_DATA_DIR}" ABSOLUTE)

add_subdirectory(core/base)
add_subdirectory(metrics)
if(RALL_BUILD_PYTHON)
  add_subdirectory(metrics/python)
endif()
add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(tools)
if(RALL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(RALL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# cmake --install build --prefix P: the binaries, and what rall reads at run time (the default
# models and the paper's values) under P/share/rall, where tools/lib data_home finds them.
install(TARGETS rall RUNTIME DESTINATION bin)
if(RALL_BUILD_BENCH)
  install(TARGETS rall_bench RUNTIME DESTINATION bin)
endif()
if(RALL_BUILD_PYTHON)
  install(TARGETS rall_metrics_python LIBRARY DESTINATION lib/rall/python)  # PYTHONPATH
endif()
install(FILES results/paper_values.json DESTINATION share/rall/results)
foreach(model quick-l12 quick-l12-l3)
  install(FILES results/models/${model}/model.safetensors results/models/${model}/training.json
                results/models/${model}/config.json
          DESTINATION share/rall/results/models/${model})
endforeach()
