# glparity_add_scene_tests: a folder of scene files as ctest tests, one per scene (and
# variant) x evaluator, through glparity-cases, listed as ctest runs as
# gtest_discover_tests's PRE_TEST mode lists (docs/runners.md "ctest").
#
#   include(GlparityCases)      # in glparity's own tree (cmake/ is on CMAKE_MODULE_PATH)
#   find_package(glparity)      # elsewhere: an installed glparity (lib/cmake/glparity/)
#
#   glparity_add_scene_tests(<prefix> <scene folder or file>...
#       [BACKENDS <ids or globs>]      evaluators (--glp-backends; default the sweep's)
#       [OUT <folder>]                 reproducers (default <build dir>/<prefix>-repro)
#       [RENDER_TIMEOUT <seconds>]     per render (--glp-timeout; ctest's TIMEOUT goes in PROPERTIES)
#       [ALLOW_KNOWN_DEVIATIONS]       a known deviation passes
#       [ARGS <glparity-cases flags>...]
#       [EXECUTABLE <target>]          default glparity-cases, else glparity::glparity-cases
#       [PROPERTIES <ctest test properties>...])
#
# The tests are <prefix>.<Suite>.<test> (src/cases/names.hpp), listed when ctest runs
# (so the executable may be built later, or be imported), with the options they run with;
# each runs `glparity-cases --gtest_filter=<Suite>.<test> --glp-scenes=...`. A skip
# (evaluator unavailable, scene n/a) is a ctest skip.
include_guard(GLOBAL)

function(glparity_add_scene_tests prefix)
  cmake_parse_arguments(G "ALLOW_KNOWN_DEVIATIONS" "OUT;RENDER_TIMEOUT;EXECUTABLE" "BACKENDS;ARGS;PROPERTIES" ${ARGN})
  set(scenes "")
  foreach(s IN LISTS G_UNPARSED_ARGUMENTS)
    get_filename_component(abs "${s}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${abs}")
      message(FATAL_ERROR "glparity_add_scene_tests(${prefix}): no such scene folder or file: ${abs}")
    endif()
    list(APPEND scenes "${abs}")
  endforeach()
  if(NOT scenes)
    message(FATAL_ERROR "glparity_add_scene_tests(${prefix}): no scene folder or file given")
  endif()
  if(NOT G_EXECUTABLE)
    if(TARGET glparity-cases)
      set(G_EXECUTABLE glparity-cases)
    elseif(TARGET glparity::glparity-cases)
      set(G_EXECUTABLE glparity::glparity-cases)
    else()
      message(FATAL_ERROR "glparity_add_scene_tests(${prefix}): no glparity-cases target (build glparity with "
                          "GoogleTest, or find_package(glparity) an installed one)")
    endif()
  endif()
  if(NOT G_OUT)
    set(G_OUT "${CMAKE_CURRENT_BINARY_DIR}/${prefix}-repro")
  endif()
  string(REPLACE ";" "," scene_list "${scenes}")
  set(args "--glp-scenes=${scene_list}" "--glp-out=${G_OUT}")
  if(G_BACKENDS)
    string(REPLACE ";" "," backends "${G_BACKENDS}")
    list(APPEND args "--glp-backends=${backends}")
  endif()
  if(G_RENDER_TIMEOUT)
    list(APPEND args "--glp-timeout=${G_RENDER_TIMEOUT}")
  endif()
  if(G_ALLOW_KNOWN_DEVIATIONS)
    list(APPEND args "--glp-allow-known-deviations")
  endif()
  list(APPEND args ${G_ARGS})
  # The tests are listed when ctest runs (the executable may be built after this call,
  # or be imported), with the same options as they run: gtest_discover_tests would list
  # them without its EXTRA_ARGS, that is the whole case tree, not this folder.
  set(arg_text "")
  foreach(a IN LISTS args)
    string(APPEND arg_text " [==[${a}]==]")
  endforeach()
  set(prop_text "")
  foreach(p IN LISTS G_PROPERTIES)
    string(APPEND prop_text " [==[${p}]==]")
  endforeach()
  string(CONCAT content
    "set(_glp_exe [==[$<TARGET_FILE:${G_EXECUTABLE}>]==])\n"
    "set(_glp_args${arg_text})\n"
    "if(NOT EXISTS \"\${_glp_exe}\")\n"
    "  add_test([==[${prefix}.NOT_BUILT]==] [==[${prefix}.NOT_BUILT]==])\n"
    "else()\n"
    "  execute_process(COMMAND \"\${_glp_exe}\" --gtest_list_tests \${_glp_args} OUTPUT_VARIABLE _glp_out\n"
    "                  ERROR_VARIABLE _glp_err RESULT_VARIABLE _glp_rc TIMEOUT 60)\n"
    "  if(NOT _glp_rc EQUAL 0)\n"
    "    # Shows why when it runs: the listing's own error.\n"
    "    add_test([==[${prefix}.LISTING_FAILED]==] \"\${_glp_exe}\" --gtest_list_tests \${_glp_args})\n"
    "  else()\n"
    "    string(REPLACE \"\\n\" \";\" _glp_lines \"\${_glp_out}\")\n"
    "    foreach(_glp_line IN LISTS _glp_lines)\n"
    "      if(_glp_line MATCHES \"^([A-Za-z0-9_]+)\\\\.$\")\n"
    "        set(_glp_suite \"\${CMAKE_MATCH_1}\")\n"
    "      elseif(_glp_line MATCHES \"^  ([A-Za-z0-9_]+)$\")\n"
    "        set(_glp_test \"\${_glp_suite}.\${CMAKE_MATCH_1}\")\n"
    "        add_test(\"${prefix}.\${_glp_test}\" \"\${_glp_exe}\" \"--gtest_filter=\${_glp_test}\" \${_glp_args})\n"
    "        set_tests_properties(\"${prefix}.\${_glp_test}\" PROPERTIES SKIP_REGULAR_EXPRESSION \"\\\\[  SKIPPED \\\\]\"${prop_text})\n"
    "      endif()\n"
    "    endforeach()\n"
    "  endif()\n"
    "endif()\n")
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${prefix}_glparity_cases.cmake")
  file(GENERATE OUTPUT "${include_file}" CONTENT "${content}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()
