# Runs cmake/NicobenchGitInfo.cmake on a directory outside any checkout (as a tarball would
# be) and on the source tree, and checks the header it writes:
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DGIT=... -P git_info_test.cmake
set(script ${SOURCE_DIR}/cmake/NicobenchGitInfo.cmake)
set(template ${SOURCE_DIR}/core/common/git_info.h.in)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/tarball/sim)

function(run_script source out)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${source} -DOUTPUT=${out}
                          -DTEMPLATE=${template} -DTREE_PATHS=sim,datasets -DGIT=${GIT}
                          -P ${script}
                  RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the script failed on ${source}")
  endif()
endfunction()

# Not a checkout: "unknown" and no tree hashes.
run_script(${WORK_DIR}/tarball ${WORK_DIR}/tarball.h)
file(READ ${WORK_DIR}/tarball.h text)
foreach(expected "kCommit = \"unknown\"" "{\"sim\", \"\"}" "{\"datasets\", \"\"}")
  string(FIND "${text}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "outside a checkout: expected '${expected}' in\n${text}")
  endif()
endforeach()

# The source tree: its HEAD commit, and written again only when the text changes.
if(GIT AND EXISTS ${SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse HEAD OUTPUT_VARIABLE head
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  run_script(${SOURCE_DIR} ${WORK_DIR}/source.h)
  file(READ ${WORK_DIR}/source.h text)
  string(FIND "${text}" "kCommit = \"${head}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected the commit ${head} in\n${text}")
  endif()
  file(TIMESTAMP ${WORK_DIR}/source.h before "%s")
  execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
  run_script(${SOURCE_DIR} ${WORK_DIR}/source.h)
  file(TIMESTAMP ${WORK_DIR}/source.h after "%s")
  if(NOT before STREQUAL after)
    message(FATAL_ERROR "an unchanged header was rewritten")
  endif()
endif()
