millsim_add_plugin(position_density KIND recorder SOURCES position_density.cpp LINK millsim::io INSTALL)
