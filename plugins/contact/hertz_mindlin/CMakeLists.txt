millsim_add_plugin(hertz_mindlin KIND contact SOURCES hertz_mindlin.cpp INSTALL)
