# Run at every build (rl/CMakeLists.txt): writes OUT, a header defining MDPO_GIT_COMMIT, the
# checkout's commit (12 hex digits, "-dirty" when tracked files differ from it), or FALLBACK
# where the source is not a git checkout (a git archive names its commit with -DMDPO_GIT_COMMIT).
# Read when building, not when configuring, so that a build made after a commit or an edit says
# so; the header is rewritten only when its text changes, so that nothing else recompiles.
# Only SRC's own checkout: an archive unpacked inside another checkout is not that one's commit.
execute_process(COMMAND git rev-parse --show-toplevel WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
file(REAL_PATH "${SRC}" src_real)
if(top)
  file(REAL_PATH "${top}" top)
endif()
if(top STREQUAL src_real)
  execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
    OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(commit)
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
elseif(FALLBACK)
  set(commit "${FALLBACK}")
else()
  set(commit unknown)
endif()
set(text "#pragma once\n#define MDPO_GIT_COMMIT \"${commit}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
