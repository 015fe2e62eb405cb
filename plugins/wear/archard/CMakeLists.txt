millsim_add_plugin(archard KIND wear SOURCES archard.cpp INSTALL)
