# Writes OUT with RESTOCK_VERSION from `git describe --always --dirty` in SOURCE ("unknown"
# outside a checkout); rewrites it only when the text changes.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${SOURCE}
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT version)
  set(version "unknown")
endif()
set(text "#pragma once\n#define RESTOCK_VERSION \"${version}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
