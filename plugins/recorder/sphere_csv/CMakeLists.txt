millsim_add_plugin(sphere_csv KIND recorder SOURCES sphere_csv.cpp INSTALL)
