millsim_add_plugin(none KIND smoother SOURCES none.cpp INSTALL)
