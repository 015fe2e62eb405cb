millsim_add_plugin(brute_force KIND detector SOURCES brute_force.cpp INSTALL)
