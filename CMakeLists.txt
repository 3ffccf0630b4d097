cmake_minimum_required(VERSION 3.20)
# RelWithDebInfo with line tables only (-g1) unless the cache says otherwise: backtraces,
# perf profiles and sanitizer reports keep function, file and line, and every compile is
# about a third faster than with full debug info (-g), which only a debugger stepping
# through locals needs (configure Debug for that).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags of RelWithDebInfo builds")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags of RelWithDebInfo builds")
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

# --- layers -------------------------------------------------------------------------
# Each folder is a library, and an include names its folder ("judge/compare.hpp"). A
# library's include root holds its own folder only (build/layers/<target>/<folder> is a
# link to it), so a header resolves only in the targets that link its layer: an include
# that points up or sideways fails to compile. docs/architecture.md draws the layers;
# .ci/check-layers.py checks the rules that a compiler cannot (ctest Layers.*).
function(glp_layer target folder)
  cmake_parse_arguments(L "" "" "SOURCES" ${ARGN})
  set(root ${CMAKE_BINARY_DIR}/layers/${target})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(folder MATCHES "^(reference|glsl)$")
    set(dir ${folder})
  else()
    set(dir src/${folder})
  endif()
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${root}/${folder} SYMBOLIC)
  if(NOT L_SOURCES)
    file(GLOB L_SOURCES CONFIGURE_DEPENDS ${dir}/*.cpp)
  endif()
  add_library(${target} STATIC ${L_SOURCES})
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# reference: the lighting equation, templated on the scalar type.
glp_layer(glparity_reference reference)
target_link_libraries(glparity_reference PUBLIC glm::glm Threads::Threads)

# glsl: the GLSL twin of the reference, generated as text (no GL needed).
file(GLOB GLP_GLSL_SOURCES CONFIGURE_DEPENDS glsl/*.cpp)
file(GLOB GLP_GLSL_FILES CONFIGURE_DEPENDS glsl/*.glsl)
set(GLP_GLSL_EMBED ${CMAKE_CURRENT_BINARY_DIR}/generated/glsl_sources.hpp)
add_custom_command(OUTPUT ${GLP_GLSL_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GLP_GLSL_EMBED} -DIN="${GLP_GLSL_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedGlsl.cmake
  DEPENDS ${GLP_GLSL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedGlsl.cmake
  COMMENT "Embedding glsl/*.glsl")
glp_layer(glparity_glsl glsl SOURCES ${GLP_GLSL_SOURCES} ${GLP_GLSL_EMBED})
target_include_directories(glparity_glsl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(glparity_glsl PUBLIC glparity_reference)

# core: the scene model, its reader and writer, the evaluator interface, number text.
glp_layer(glparity_core core)
target_link_libraries(glparity_core PUBLIC glparity_reference nlohmann_json::nlohmann_json)
target_compile_definitions(glparity_core PUBLIC
  GLP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  $<$<BOOL:${GLP_WITH_OSMESA}>:GLP_HAVE_OSMESA=1>
  $<$<BOOL:${GLP_WITH_EGL}>:GLP_HAVE_EGL=1>)
# The tool version every machine-readable output carries (core/provenance.hpp): the
# project version, and `git describe` of the checkout when configured in one.
set(GLP_TOOL_VERSION "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=10
                  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE GLP_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(GLP_GIT_DESCRIBE)
    set(GLP_TOOL_VERSION "${PROJECT_VERSION}+g${GLP_GIT_DESCRIBE}")
  endif()
endif()
set_source_files_properties(src/core/provenance.cpp PROPERTIES COMPILE_DEFINITIONS "GLP_TOOL_VERSION=\"${GLP_TOOL_VERSION}\"")

# judge: tolerances, comparison, deviations, the evaluator loop. Knows no evaluator.
glp_layer(glparity_judge judge)
target_link_libraries(glparity_judge PUBLIC glparity_core)

# gl: the evaluators (each GL one in an isolated child process), their selection and
# the state -> GL call list.
file(GLOB GLP_GL_SOURCES CONFIGURE_DEPENDS src/gl/*.cpp)
if(NOT GLP_WITH_OSMESA)
  list(FILTER GLP_GL_SOURCES EXCLUDE REGEX "/osmesa_[^/]*$")
endif()
if(NOT GLP_WITH_EGL)
  list(FILTER GLP_GL_SOURCES EXCLUDE REGEX "/egl_[^/]*$")
endif()
glp_layer(glparity_gl gl SOURCES ${GLP_GL_SOURCES})
target_link_libraries(glparity_gl PUBLIC glparity_core glparity_glsl)
if(GLP_WITH_OSMESA)
  # Not linked: opened on first use (gl/common_context.hpp preloadOsmesa), so that
  # start-up does not load it and the LLVM it brings. Its header, and where it was found.
  target_include_directories(glparity_gl PUBLIC ${OSMesa_INCLUDE_DIR})
  target_link_libraries(glparity_gl PUBLIC ${CMAKE_DL_LIBS})
  get_filename_component(GLP_OSMESA_REAL "${OSMesa_LIBRARY}" REALPATH)
  set_property(SOURCE src/gl/osmesa_context.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               "GLP_OSMESA_LIBRARY=\"${GLP_OSMESA_REAL}\"")
endif()
if(GLP_WITH_EGL)
  # EGL::EGL, and dlopen for an implementation's libEGL (gl/egl_dispatch.hpp) and the GLES1
  # and GLES2 evaluators' fallbacks to libGLESv1_CM.so.1 and libGLESv2.so.2
  # (gl/gles1_api.hpp, gl/gles2_api.hpp), opened, never linked.
  target_link_libraries(glparity_gl PUBLIC EGL::EGL ${CMAKE_DL_LIBS})
endif()

# report: text, JSON, images. Renders nothing. OpenImageIO is not linked: it sits in a
# module loaded on the first image written or read (report/image_module.hpp), so that
# start-up does not map its ~260 shared libraries.
include(GNUInstallDirs)
add_library(glparity_oiio MODULE src/report/oiio/image_module_oiio.cpp)
target_include_directories(glparity_oiio PRIVATE ${CMAKE_BINARY_DIR}/layers/glparity_report)
target_link_libraries(glparity_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(glparity_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
glp_layer(glparity_report report)
target_link_libraries(glparity_report PUBLIC glparity_judge ${CMAKE_DL_LIBS})
# Where the module is looked for (report/image_module.hpp): relative to an installed
# executable, then in the build tree.
file(RELATIVE_PATH GLP_IMAGE_MODULE_INSTALL_REL ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/glparity)
target_compile_definitions(glparity_report PRIVATE
  GLP_IMAGE_MODULE_INSTALL_REL="${GLP_IMAGE_MODULE_INSTALL_REL}"
  GLP_IMAGE_MODULE_BUILD_PATH="$<TARGET_FILE:glparity_oiio>")
add_dependencies(glparity_report glparity_oiio)

# tools: one library per analysis; none includes another.
foreach(tool sweep stability timing teach gl_errors)
  glp_layer(glparity_${tool} tools/${tool})
  target_link_libraries(glparity_${tool} PUBLIC glparity_judge glparity_report glparity_gl)
endforeach()
set(GLP_TOOL_LIBS glparity_sweep glparity_stability glparity_timing glparity_teach glparity_gl_errors)

# cli: the tool.
find_package(CLI11 CONFIG REQUIRED)
file(GLOB GLP_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(glparity ${GLP_CLI_SOURCES})
set(GLP_CLI_ROOT ${CMAKE_BINARY_DIR}/layers/glparity)
file(MAKE_DIRECTORY ${GLP_CLI_ROOT})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/cli ${GLP_CLI_ROOT}/cli SYMBOLIC)
target_include_directories(glparity PRIVATE ${GLP_CLI_ROOT})
target_link_libraries(glparity PRIVATE ${GLP_TOOL_LIBS} CLI11::CLI11)

# cases: glparity-cases, the sweep's cases as GoogleTest tests for the runners that run
# gtest binaries (ctest, gtest-parallel, deqp-runner; docs/runners.md). Built beside
# glparity when GoogleTest is found; src/cases/main.cpp is its main, the rest a layer.
find_package(GTest QUIET)
if(GTest_FOUND)
  file(GLOB GLP_CASES_SOURCES CONFIGURE_DEPENDS src/cases/*.cpp)
  list(FILTER GLP_CASES_SOURCES EXCLUDE REGEX "/main\\.cpp$")
  glp_layer(glparity_cases cases SOURCES ${GLP_CASES_SOURCES})
  target_link_libraries(glparity_cases PUBLIC glparity_sweep)
  add_executable(glparity-cases src/cases/main.cpp)
  target_link_libraries(glparity-cases PRIVATE glparity_cases GTest::gtest)
else()
  message(STATUS "glparity: GoogleTest not found (Debian: libgtest-dev): glparity-cases is left out")
endif()
include(GlparityCases)

# --- install ------------------------------------------------------------------------
# <prefix>/bin/glparity, its image module in <prefix>/lib/glparity/, the data it reads
# (core/data_dir.hpp) in <prefix>/share/glparity/, the manual in <prefix>/share/doc/glparity/.
install(TARGETS glparity RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET glparity-cases)
  install(TARGETS glparity-cases RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# find_package(glparity) in a project of its own: glparity_add_scene_tests() and the
# imported glparity::glparity-cases (docs/runners.md).
set(GLP_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/glparity)
file(RELATIVE_PATH GLP_CONFIG_BINDIR_REL ${CMAKE_INSTALL_PREFIX}/${GLP_CMAKE_INSTALL_DIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR})
configure_file(cmake/glparityConfig.cmake.in ${CMAKE_BINARY_DIR}/glparityConfig.cmake @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/glparityConfig.cmake cmake/GlparityCases.cmake DESTINATION ${GLP_CMAKE_INSTALL_DIR})
install(TARGETS glparity_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glparity)
install(DIRECTORY scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/glparity)
install(DIRECTORY tests/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/glparity/tests)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(RELATIVE_PATH GLP_DATA_INSTALL_REL ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/glparity)
set_property(SOURCE src/core/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             "GLP_DATA_INSTALL_REL=\"${GLP_DATA_INSTALL_REL}\"")

option(GLP_BUILD_BENCH "Build the Google Benchmark target 'bench'" ON)
if(GLP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
