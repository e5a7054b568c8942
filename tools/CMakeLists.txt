# Programs beside the suite: ser-mutate (its mutation score) and ser-expected (the expected/ files).
add_subdirectory(mutate)
add_subdirectory(expected)
