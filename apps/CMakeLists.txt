add_subdirectory(wayword)
