millsim_add_plugin(relaxation KIND smoother SOURCES relaxation.cpp INSTALL)
