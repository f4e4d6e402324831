# Prints field KEY of the JSON file FILE (nested keys separated by ';'), failing when the file
# is not valid JSON or lacks the field: the robustness test reads summaries with no tool beyond
# CMake. Usage: cmake -DFILE=summary.json -DKEY=interrupted -P json_field.cmake
file(READ "${FILE}" text)
string(JSON value ERROR_VARIABLE error GET "${text}" ${KEY})
if(error)
  message(FATAL_ERROR "${FILE}: ${error}")
endif()
message(NOTICE "${value}")
