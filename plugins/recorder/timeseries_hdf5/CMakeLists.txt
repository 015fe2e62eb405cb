millsim_add_plugin(timeseries_hdf5 KIND recorder SOURCES timeseries_hdf5.cpp LINK millsim::io INSTALL)
