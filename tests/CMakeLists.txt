find_package(GTest)
if(NOT GTest_FOUND)
  # The tool builds without it; the test command installs it first (bash .ci/install-deps --dev).
  message(STATUS "glparity: GoogleTest not found (Debian: libgtest-dev): the tests are left out")
  return()
endif()
include(GoogleTest)
# The tests mirror the source folders (unit/judge/ tests src/judge/, ...); the helpers
# shared by several (cli_run.hpp, gl_skip.hpp, test_sweep_util.hpp) sit in unit/.
file(GLOB_RECURSE GLP_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(glparity_tests ${GLP_TEST_SOURCES})
target_link_libraries(glparity_tests PRIVATE ${GLP_TOOL_LIBS} glparity_cases GTest::gtest GTest::gtest_main)
target_compile_definitions(glparity_tests PRIVATE
  GLP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GLP_CLI_PATH="$<TARGET_FILE:glparity>"
  GLP_CASES_PATH="$<TARGET_FILE:glparity-cases>")
target_include_directories(glparity_tests PRIVATE ${PROJECT_BINARY_DIR}/generated  # glsl_sources.hpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/unit)                 # the shared test helpers
add_dependencies(glparity_tests glparity glparity-cases glparity_oiio)
gtest_discover_tests(glparity_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Stand-alone reproducers of Mesa deviations (tests/repro/*.c, plain C against OSMesa,
# no glparity code). One that checks itself exits 0 while its deviation reproduces, so
# ctest notices when Mesa fixes it (then unpin it in known_deviations.json); 2 = no
# context (skipped).
if(GLP_WITH_OSMESA)
  enable_language(C)
  foreach(repro mesa-ff-shininess0-lit-exponent mesa-signed-normalized-gl42-rule)
    string(REPLACE "-" "_" target repro_${repro})
    add_executable(${target} repro/${repro}.c)
    target_link_libraries(${target} PRIVATE OSMesa::OSMesa m)
    add_test(NAME Repro.${repro} COMMAND ${target})
    set_tests_properties(Repro.${repro} PROPERTIES SKIP_RETURN_CODE 2 TIMEOUT 120)
  endforeach()
endif()
# The GLES 1.1 one (plain C against libEGL and libGLESv1_CM), on llvmpipe, the driver it is about.
find_library(GLP_GLESV1_CM_LIBRARY NAMES GLESv1_CM)
find_path(GLP_GLES1_INCLUDE_DIR GLES/gl.h)
if(GLP_WITH_EGL AND GLP_GLESV1_CM_LIBRARY AND GLP_GLES1_INCLUDE_DIR)
  enable_language(C)
  add_executable(repro_llvmpipe_gl_fixed_array_scale repro/llvmpipe-gl-fixed-array-scale.c)
  target_include_directories(repro_llvmpipe_gl_fixed_array_scale PRIVATE ${GLP_GLES1_INCLUDE_DIR})
  target_link_libraries(repro_llvmpipe_gl_fixed_array_scale PRIVATE EGL::EGL ${GLP_GLESV1_CM_LIBRARY})
  add_test(NAME Repro.llvmpipe-gl-fixed-array-scale COMMAND repro_llvmpipe_gl_fixed_array_scale)
  set_tests_properties(Repro.llvmpipe-gl-fixed-array-scale PROPERTIES SKIP_RETURN_CODE 2 TIMEOUT 120
                       ENVIRONMENT "GALLIUM_DRIVER=llvmpipe;LIBGL_ALWAYS_SOFTWARE=1")
endif()

# The softpipe core-profile one (plain C against libEGL and libGL), on softpipe.
find_library(GLP_GL_LIBRARY NAMES GL)
if(GLP_WITH_EGL AND GLP_GL_LIBRARY)
  enable_language(C)
  add_executable(repro_softpipe_glsl_points_back_facing repro/softpipe-glsl-points-back-facing.c)
  target_link_libraries(repro_softpipe_glsl_points_back_facing PRIVATE EGL::EGL ${GLP_GL_LIBRARY})
  add_test(NAME Repro.softpipe-glsl-points-back-facing COMMAND repro_softpipe_glsl_points_back_facing)
  set_tests_properties(Repro.softpipe-glsl-points-back-facing PROPERTIES SKIP_RETURN_CODE 2 TIMEOUT 120
                       ENVIRONMENT "GALLIUM_DRIVER=softpipe;LIBGL_ALWAYS_SOFTWARE=1")
endif()

# A library with all of OSMesa's and EGL's entry points glparity opens but one each, for the
# tests of --implementation (unit/gl/test_implementations.cpp: the missing symbol is named).
enable_language(C)
add_library(glp_test_partial_gl SHARED implementations/partial_gl.c)
target_compile_definitions(glparity_tests PRIVATE GLP_PARTIAL_GL_PATH="$<TARGET_FILE:glp_test_partial_gl>")
add_dependencies(glparity_tests glp_test_partial_gl)

# The pinned outputs (tests/pinned/): the corpus run's JSON and a 300-state random sweep's
# CSV, failures file and reproducers, compared, timings aside, with copies made before the
# code was last reorganized (.ci/pinned.py). 77 = no GL context here (skipped).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Pinned.RunAndSweepOutputs
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/pinned.py check ${PROJECT_BINARY_DIR})
  # The longest test (minutes): started first, so that it does not run alone at the end.
  set_tests_properties(Pinned.RunAndSweepOutputs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 COST 10000)
endif()

# `cmake --install` into a temporary prefix, then the installed glparity run from outside
# the source tree: it finds its data and its image module there (tests/install/).
if(Python3_Interpreter_FOUND)
  add_test(NAME Install.TheInstalledToolRunsWithItsOwnDataAndImageModule
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.py
                   ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
endif()

# Every machine-readable output validates against its schema in docs/schemas/
# (tests/schemas/check_schemas.py). Debian's python3, where python3-jsonschema and
# python3-lxml are installed (.ci/install-deps --dev), even when another python3 comes
# first on PATH. 77 = no GL context here (skipped).
find_program(GLP_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GLP_SYSTEM_PYTHON3)
  set(GLP_SYSTEM_PYTHON3 ${Python3_EXECUTABLE})
endif()
if(GLP_SYSTEM_PYTHON3)
  add_test(NAME Schemas.OutputsValidate
           COMMAND ${GLP_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/schemas/check_schemas.py ${PROJECT_BINARY_DIR})
  set_tests_properties(Schemas.OutputsValidate PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 COST 500)
endif()

# The CI recipes of docs/ci/ (GitLab parallel:, a GitHub Actions matrix, a Kubernetes
# Indexed Job) run as written: the shards side by side with each system's variables,
# then the merge against a baseline (tests/ci/check_recipes.py). 77 = no GL context.
if(GLP_SYSTEM_PYTHON3)
  add_test(NAME CiRecipes.RunAsTheyAreWritten
           COMMAND ${GLP_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ci/check_recipes.py ${PROJECT_BINARY_DIR})
  set_tests_properties(CiRecipes.RunAsTheyAreWritten PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 COST 800)
endif()

# The layer rules (docs/architecture.md): every include points down, no evaluator kind
# read from an id or a concrete type outside src/gl/, no status read from a message or
# compared as a string; and each rule refuses a breach planted in a copy of the tree.
if(Python3_Interpreter_FOUND)
  add_test(NAME Layers.IncludeRules COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check-layers.py)
  add_test(NAME Layers.PlantedEdgesRefused COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check-layers.py --self-test)
endif()

# glparity-cases under the runners (tests/runners/check_runners.py drives it as
# deqp-runner's gtest mode and gtest-parallel do; docs/runners.md): gtest's flags, groups
# with a crash and a hang planted in their middle, one process per test and shards side
# by side. Runners.Failures needs GL (77 = no context here: skipped).
if(Python3_Interpreter_FOUND)
  foreach(mode gtest deqp parallel failures)
    string(SUBSTRING ${mode} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${mode} 1 -1 rest)
    add_test(NAME Runners.${first}${rest}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/runners/check_runners.py
                     $<TARGET_FILE:glparity-cases> $<TARGET_FILE:glparity> ${mode})
    set_tests_properties(Runners.${first}${rest} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
endif()

# A scene folder as ctest tests, one per scene x evaluator, as a project of its own
# would add it (cmake/GlparityCases.cmake).
glparity_add_scene_tests(SceneFolder ${CMAKE_CURRENT_SOURCE_DIR}/runners/scenes
                         BACKENDS reference-float ff-osmesa-llvmpipe glsl-vertex-llvmpipe
                         PROPERTIES TIMEOUT 300)
