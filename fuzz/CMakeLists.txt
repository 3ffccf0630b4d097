# libFuzzer harnesses: the scene parser, the mesh loaders and the
# reference evaluator. Needs clang. Either stand-alone (what .ci/fuzz does):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
#   build-fuzz/fuzz_scene -max_total_time=60 -dict=fuzz/scene.dict NEW_DIR fuzz/corpus/fuzz_scene
# or from the top-level build with add_subdirectory(fuzz) and -DGLP_FUZZ=ON.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(glparity_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
  endif()
  find_package(glm REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  add_compile_options(-Wall -Wextra)
  option(GLP_FUZZ "Build the libFuzzer harnesses (needs clang)" ON)
else()
  option(GLP_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
endif()
if(NOT GLP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GLP_FUZZ=ON needs clang (configure with CXX=clang++): libFuzzer comes with clang "
                      "(Debian: clang-14 and libclang-rt-14-dev)")
endif()

get_filename_component(GLP_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# The code under test is compiled again here, instrumented for coverage and with
# ASan + UBSan (any report aborts, which libFuzzer records as a crash).
set(GLP_FUZZ_COMPILE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                     -fno-omit-frame-pointer -g)
set(GLP_FUZZ_LINK -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

file(GLOB GLP_FUZZ_REFERENCE_SOURCES CONFIGURE_DEPENDS ${GLP_ROOT}/reference/*.cpp)
add_library(glparity_fuzz_code STATIC
  ${GLP_FUZZ_REFERENCE_SOURCES}
  ${GLP_ROOT}/src/core/scene.cpp
  ${GLP_ROOT}/src/core/scene_json.cpp
  ${GLP_ROOT}/src/core/scene_fields.cpp
  ${GLP_ROOT}/src/core/scene_lighting.cpp
  ${GLP_ROOT}/src/core/scene_mesh.cpp
  ${GLP_ROOT}/src/core/data_dir.cpp
  ${GLP_ROOT}/src/core/mesh_io.cpp)
target_include_directories(glparity_fuzz_code PUBLIC ${GLP_ROOT} ${GLP_ROOT}/src)
target_link_libraries(glparity_fuzz_code PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(glparity_fuzz_code PUBLIC GLP_SOURCE_DIR="${GLP_ROOT}")
target_compile_options(glparity_fuzz_code PUBLIC ${GLP_FUZZ_COMPILE})
target_link_options(glparity_fuzz_code PUBLIC ${GLP_FUZZ_LINK})

foreach(h fuzz_scene fuzz_mesh fuzz_reference)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE glparity_fuzz_code)
endforeach()
target_compile_definitions(fuzz_scene PRIVATE GLP_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
