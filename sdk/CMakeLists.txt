# One folder per component; each adds a wayword::<component> target.
add_subdirectory(core)
