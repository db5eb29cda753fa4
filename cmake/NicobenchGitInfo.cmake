# Writes the build's provenance header (core/common/git_info.h.in -> OUTPUT): the git commit
# of SOURCE_DIR ("-dirty" with uncommitted changes) and the tree hashes at HEAD of
# TREE_PATHS ("" for a path with uncommitted changes). Without git or outside a checkout (a
# tarball) the commit is "unknown" and every tree hash "". Run at configure time and, as a
# target, before every build; the header is replaced only when its text changes, so only
# build_info.cc recompiles when HEAD moves.
#
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -DTEMPLATE=... -DTREE_PATHS=a,b [-DGIT=...] -P this
function(nicobench_git out_var)
  set(${out_var} "" PARENT_SCOPE)
  if(NOT GIT)
    return()
  endif()
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" ${ARGN}
                  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(status EQUAL 0)
    set(${out_var} "${output}" PARENT_SCOPE)
  else()
    set(${out_var} "<failed>" PARENT_SCOPE)
  endif()
endfunction()

set(NICOBENCH_GIT_COMMIT "unknown")
# Only a checkout whose top is SOURCE_DIR: a tarball unpacked inside another repository is
# not that repository's commit.
nicobench_git(top rev-parse --show-toplevel)
get_filename_component(source_real "${SOURCE_DIR}" REALPATH)
if(NOT top STREQUAL "" AND NOT top STREQUAL "<failed>")
  get_filename_component(top "${top}" REALPATH)
endif()
if(top STREQUAL source_real)
  nicobench_git(hash rev-parse HEAD)
  nicobench_git(changes status --porcelain --untracked-files=no)
  if(NOT hash STREQUAL "<failed>" AND NOT changes STREQUAL "<failed>")
    set(NICOBENCH_GIT_COMMIT "${hash}")
    if(NOT changes STREQUAL "")
      string(APPEND NICOBENCH_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()

set(NICOBENCH_SOURCE_TREES "")
string(REPLACE "," ";" TREE_PATHS "${TREE_PATHS}")
foreach(path IN LISTS TREE_PATHS)
  set(tree "")
  if(NOT NICOBENCH_GIT_COMMIT STREQUAL "unknown")
    nicobench_git(tree rev-parse "HEAD:${path}")
    nicobench_git(changes status --porcelain --untracked-files=no -- "${path}")
    if(tree STREQUAL "<failed>" OR NOT changes STREQUAL "")
      set(tree "")
    endif()
  endif()
  string(APPEND NICOBENCH_SOURCE_TREES "    {\"${path}\", \"${tree}\"},\n")
endforeach()

configure_file("${TEMPLATE}" "${OUTPUT}.tmp" @ONLY)
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
