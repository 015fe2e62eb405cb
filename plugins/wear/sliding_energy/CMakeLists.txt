millsim_add_plugin(sliding_energy KIND wear SOURCES sliding_energy.cpp INSTALL)
