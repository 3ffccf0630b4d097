# Sanitizer builds: -DGLP_SANITIZE=address,undefined builds every target
# with those sanitizers (include this file before any target is defined).
#   address    AddressSanitizer (+ LeakSanitizer)
#   undefined  UndefinedBehaviorSanitizer, strict: the first report aborts
#              (-fno-sanitize-recover=undefined); float-cast-overflow is added
#              because GCC leaves it out of "undefined" (a double -> int
#              conversion out of range is UB, e.g. a pixel index from a huge window
#              coordinate)
#   thread, memory (clang), ... are passed through as they are.
# Runtime options (ASAN_OPTIONS, UBSAN_OPTIONS, LSAN_OPTIONS) are set by .ci/sanitize.
include_guard(GLOBAL)
set(GLP_SANITIZE "" CACHE STRING "Sanitizers to build with, comma-separated (e.g. address,undefined)")
if(GLP_SANITIZE)
  string(REPLACE ";" "," _glp_san "${GLP_SANITIZE}")
  string(REPLACE " " "" _glp_san "${_glp_san}")
  set(_glp_san_flags -fsanitize=${_glp_san} -fno-omit-frame-pointer)
  if(_glp_san MATCHES "(^|,)undefined(,|$)")
    list(APPEND _glp_san_flags -fsanitize=float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow)
  endif()
  add_compile_options(${_glp_san_flags})
  add_link_options(${_glp_san_flags})
  message(STATUS "glparity: building with ${_glp_san_flags}")
  unset(_glp_san)
  unset(_glp_san_flags)
endif()
