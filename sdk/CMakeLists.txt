# One folder per component; each adds a wayword::<component> target.
add_subdirectory(core)
if(TARGET Eigen3::Eigen)
  add_subdirectory(smoother)
endif()
add_subdirectory(textspot)
