# One MODULE library per physics backend; a new engine is a new folder here.
add_subdirectory(ode)
add_subdirectory(bullet)
add_subdirectory(simbody)
