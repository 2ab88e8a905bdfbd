# Writes OUT (a C++ file defining superdem::code_version()) from `git describe` of SOURCE_DIR,
# and leaves it untouched when the text is the same, so that an unchanged tree recompiles
# nothing. Run at every build by the superdem_version target (CMakeLists.txt).
execute_process(COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --tags
                OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT git_describe)
  set(git_describe "unknown")
endif()
set(text "// Written by cmake/version.cmake at build time: do not edit.\n#include \"version/version.hpp\"\n\nconst char* superdem::code_version() { return \"${PROJECT_VERSION}+${git_describe}\"; }\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
