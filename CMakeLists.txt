cmake_minimum_required(VERSION 3.20)
project(glparity VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(GLP_WITH_OSMESA "Build the OSMesa fixed-function evaluator" ON)
option(GLP_WITH_EGL "Build the EGL evaluators (GLSL, fixed function)" ON)
option(GLP_BUILD_TESTS "Build the tests" ON)

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian's OpenImageIOConfig.cmake insists on the command-line tools and the Python
# bindings being installed; the pkg-config file has no such demands.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Threads REQUIRED)

if(GLP_WITH_OSMESA)
  find_package(OSMesa)
  if(NOT OSMesa_FOUND)
    message(STATUS "glparity: OSMesa not found: the ff-osmesa-* evaluators are left out")
    set(GLP_WITH_OSMESA OFF)
  endif()
endif()
if(GLP_WITH_EGL)
  find_package(EGL)
  if(NOT EGL_FOUND)
    message(STATUS "glparity: EGL not found: the EGL evaluators (glsl-*, ff-egl-*) are left out")
    set(GLP_WITH_EGL OFF)
  endif()
endif()

add_compile_options(-Wall -Wextra)

# --- reference: the lighting equation, templated on the scalar type -----------
file(GLOB GLP_REFERENCE_SOURCES CONFIGURE_DEPENDS reference/*.cpp)
add_library(glparity_reference STATIC ${GLP_REFERENCE_SOURCES})
target_include_directories(glparity_reference PUBLIC reference)
target_link_libraries(glparity_reference PUBLIC glm::glm Threads::Threads)

# --- glsl: shader generation (pure text, no GL needed) -------------------------
file(GLOB GLP_GLSL_SOURCES CONFIGURE_DEPENDS glsl/*.cpp)
file(GLOB GLP_GLSL_FILES CONFIGURE_DEPENDS glsl/*.glsl)
set(GLP_GLSL_EMBED ${CMAKE_CURRENT_BINARY_DIR}/generated/glsl_sources.hpp)
add_custom_command(OUTPUT ${GLP_GLSL_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GLP_GLSL_EMBED} -DIN="${GLP_GLSL_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedGlsl.cmake
  DEPENDS ${GLP_GLSL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedGlsl.cmake
  COMMENT "Embedding glsl/*.glsl")
add_library(glparity_glsl STATIC ${GLP_GLSL_SOURCES} ${GLP_GLSL_EMBED})
target_include_directories(glparity_glsl PUBLIC glsl ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(glparity_glsl PUBLIC glparity_reference)

# --- core: scenes, meshes, samples, comparison, report --------------------------
file(GLOB GLP_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/report/*.cpp)
add_library(glparity_core STATIC ${GLP_CORE_SOURCES})
target_include_directories(glparity_core PUBLIC src/core src/report)
target_link_libraries(glparity_core PUBLIC glparity_reference nlohmann_json::nlohmann_json
                      PkgConfig::OIIO)
target_compile_definitions(glparity_core PUBLIC
  GLP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  $<$<BOOL:${GLP_WITH_OSMESA}>:GLP_HAVE_OSMESA=1>
  $<$<BOOL:${GLP_WITH_EGL}>:GLP_HAVE_EGL=1>)

# --- gl: the GL evaluators (each runs in an isolated child process) -------------
file(GLOB GLP_GL_COMMON CONFIGURE_DEPENDS src/gl/common_*.cpp src/gl/backend_*.cpp)
set(GLP_GL_SOURCES ${GLP_GL_COMMON})
if(GLP_WITH_OSMESA)
  file(GLOB GLP_GL_OSMESA CONFIGURE_DEPENDS src/gl/osmesa_*.cpp)
  list(APPEND GLP_GL_SOURCES ${GLP_GL_OSMESA})
endif()
if(GLP_WITH_EGL)
  file(GLOB GLP_GL_EGL CONFIGURE_DEPENDS src/gl/egl_*.cpp)
  list(APPEND GLP_GL_SOURCES ${GLP_GL_EGL})
endif()
add_library(glparity_gl STATIC ${GLP_GL_SOURCES})
target_include_directories(glparity_gl PUBLIC src/gl)
target_link_libraries(glparity_gl PUBLIC glparity_core glparity_glsl)
if(GLP_WITH_OSMESA)
  target_link_libraries(glparity_gl PUBLIC OSMesa::OSMesa)
endif()
if(GLP_WITH_EGL)
  target_link_libraries(glparity_gl PUBLIC EGL::EGL)
endif()

# --- tools: the analyses behind the subcommands (stability, timing, teaching, sweeps)
file(GLOB GLP_TOOLS_SOURCES CONFIGURE_DEPENDS src/tools/*.cpp)
add_library(glparity_tools STATIC ${GLP_TOOLS_SOURCES})
target_include_directories(glparity_tools PUBLIC src/tools)
target_link_libraries(glparity_tools PUBLIC glparity_gl)

# --- the tool -------------------------------------------------------------------
find_package(CLI11 CONFIG REQUIRED)
file(GLOB GLP_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(glparity ${GLP_CLI_SOURCES})
target_include_directories(glparity PRIVATE src/cli)
target_link_libraries(glparity PRIVATE glparity_tools CLI11::CLI11)

option(GLP_BUILD_BENCH "Build the Google Benchmark target 'bench'" ON)
if(GLP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
