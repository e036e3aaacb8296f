# Global sanitizer flags: every object, tests included, must be instrumented alike,
# so these are directory-wide rather than per target.
if(WAYWORD_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(WAYWORD_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT WAYWORD_SANITIZE STREQUAL "")
  message(FATAL_ERROR "WAYWORD_SANITIZE must be empty, 'address' or 'thread', not '${WAYWORD_SANITIZE}'")
endif()
