# BESTPICK_SANITIZE=address;undefined builds everything with those sanitizers, failing on the first report.
if(BESTPICK_SANITIZE)
  string(REPLACE ";" "," _bestpick_sanitizers "${BESTPICK_SANITIZE}")
  add_compile_options(-fsanitize=${_bestpick_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_bestpick_sanitizers})
  message(STATUS "bestpick: sanitizers ${_bestpick_sanitizers}")
endif()
