millsim_add_plugin(hertz_mindlin KIND contact_law SOURCES hertz_mindlin.cpp INSTALL)
