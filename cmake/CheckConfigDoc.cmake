# docs/config.md must equal `rubble config --markdown` (regenerate with that command).
execute_process(COMMAND ${RUBBLE} config --markdown OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rubble config --markdown failed (${rc})")
endif()
file(READ ${DOC} checked_in)
if(NOT generated STREQUAL checked_in)
  message(FATAL_ERROR "${DOC} is out of date: run `build/bin/rubble config --markdown > docs/config.md`")
endif()
