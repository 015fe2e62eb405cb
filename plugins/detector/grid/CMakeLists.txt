millsim_add_plugin(grid KIND detector SOURCES grid.cpp INSTALL)
