millsim_add_plugin(finnie KIND wear SOURCES finnie.cpp INSTALL)
