# ctest: core/ must never include MuJoCo, OSMesa or anything from sim/ (the brain sees the world only
# through the backend interface), and batch/ neither (the harness runs verbs as processes and reads
# what they write). Fails naming every offending line.
file(GLOB_RECURSE files "${ROOT}/core/*.h" "${ROOT}/core/*.cpp" "${ROOT}/batch/*.h" "${ROOT}/batch/*.cpp")
set(bad "")
foreach(f ${files})
  file(STRINGS "${f}" lines REGEX "#include[ \t]*[<\"](mujoco/|GL/|sim/|cli/)")
  foreach(l ${lines})
    string(APPEND bad "\n  ${f}: ${l}")
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "core/ or batch/ includes simulator or CLI headers:${bad}")
endif()
list(LENGTH files n)
message(STATUS "core and batch boundary: ${n} files, no simulator includes")
