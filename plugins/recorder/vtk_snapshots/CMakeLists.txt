millsim_add_plugin(vtk_snapshots KIND recorder SOURCES vtk_snapshots.cpp LINK millsim::io INSTALL)
target_link_libraries(vtk_snapshots PRIVATE VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
