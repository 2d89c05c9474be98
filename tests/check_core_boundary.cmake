# ctest: core/ must never include MuJoCo, OSMesa or anything from sim/ (the brain sees the world only
# through the backend interface), and batch/ neither (the harness runs verbs as processes and reads
# what they write); sim/ needs neither the harness nor the benchmarks nor the CLI; bench/ and cli/
# reach the simulator only through sim/'s headers, and bench/ never includes the CLI (the CLI
# parses arguments and calls bench/). Fails naming every offending
# line.
set(bad "")
function(check_includes pattern regex)
  file(GLOB_RECURSE files ${pattern})
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "#include[ \t]*[<\"](${regex})")
    foreach(l ${lines})
      set(bad "${bad}\n  ${f}: ${l}" PARENT_SCOPE)
      string(APPEND bad "\n  ${f}: ${l}")
    endforeach()
  endforeach()
  list(LENGTH files n)
  message(STATUS "${pattern}: ${n} files checked")
endfunction()
foreach(folder core batch)
  check_includes("${ROOT}/${folder}/*.[hc]*" "mujoco/|GL/|sim/|cli/|bench/")
endforeach()
check_includes("${ROOT}/sim/*.[hc]*" "batch/|bench/|cli/")
check_includes("${ROOT}/bench/*.[hc]*" "mujoco/|GL/|cli/")
check_includes("${ROOT}/bench/common/*.[hc]*" "sim/")  # the shared parts need no simulator
check_includes("${ROOT}/cli/*.[hc]*" "mujoco/|GL/")
# Nor does the CLI touch MuJoCo's types or calls through those headers.
foreach(folder cli)
  file(GLOB_RECURSE files "${ROOT}/${folder}/*.[hc]*")
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "(^|[^A-Za-z_])(mj[A-Z][A-Za-z]*|mj[a-z]?_[a-z][A-Za-z]*)[^A-Za-z_]")
    foreach(l ${lines})
      string(APPEND bad "\n  ${f}: ${l}")
    endforeach()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "an include or a MuJoCo name crosses a folder's boundary (docs/architecture.md, Layout):${bad}")
endif()
