add_subdirectory(dem)
add_subdirectory(reduced)
add_subdirectory(io)
add_subdirectory(scene)
