millsim_add_plugin(energy_csv KIND recorder SOURCES energy_csv.cpp INSTALL)
