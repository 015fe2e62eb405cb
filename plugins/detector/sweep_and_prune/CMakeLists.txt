millsim_add_plugin(sweep_and_prune KIND detector SOURCES sweep_and_prune.cpp INSTALL)
