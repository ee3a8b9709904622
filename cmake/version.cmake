# version.cmake — run at every build (cmake -P, from CMakeLists.txt's drt_version target):
# writes OUT, a header defining DRT_VERSION as drt's version and the commit it is built from
# (git describe, "-dirty" with uncommitted changes), and rewrites it only when that changed,
# so an unchanged tree rebuilds nothing. Partials record it (README "Rendering on a cluster").
execute_process(COMMAND git -C "${SOURCE}" describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR NOT commit)
  set(commit "unknown")
endif()
set(text "#define DRT_VERSION \"${VERSION}+${commit}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
